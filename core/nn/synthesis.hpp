#pragma once
// Reach motions from the network chain (paper, Figure 1): a batch of reach
// parameters -> chained evaluation from the standing start pose -> cubic
// B-spline through the 11 keyframes -> dense frames at the requested fps.
// The duration follows from the synthesised palm path length L and the
// requested peak speed v by the ground truth's timing rule (gaze lead, then
// minimum jerk T = 1.875 L / v no faster than Fitts's law, then a settle),
// and the clip's ends are held as the ground truth holds them (anchor_ends):
// the body still while the gaze leads, the hand at rest on the goal at the end.
// Post-processing (paper, section 2.3: "can be further post-processed using
// inverse kinematics") projects every frame into the joint ranges, corrects
// the end pose so the palm meets the goal, blends that correction in over
// the motion with the minimum-jerk weight so nothing pops, re-plants the feet
// in every frame, sets the head and free arm as the ground truth does and
// pushes self-colliding frames apart.
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "core/generate/reach_timing.hpp"
#include "core/nn/network_chain.hpp"
#include "core/skeleton.hpp"

namespace reachdb::nn {

// Post-processing of one motion, supplied by the whole-body IK
// (core/nn/ik_correction.hpp wraps core/generate's). One corrector is made
// per motion and used by one thread, so it may cache the body.
class MotionCorrector {
  public:
    virtual ~MotionCorrector() = default;
    // The end pose moved so that, with its legs planted (plant_feet), the
    // palm meets the request's goal position and rotation.
    virtual Result<Pose> correct_end(const Pose& end_pose) = 0;
    // Every frame but the first (the start pose) with its legs re-solved onto
    // the planted feet (and the pelvis lowered where a leg could not reach);
    // everything else unchanged. Fails on a bad pose vector.
    virtual Status plant_feet(std::vector<PoseVector>& frames, double fps) = 0;
    // Frames (all but the first, the start pose) whose self-collision
    // clearance is below the margin pushed apart, the change faded in and
    // out over the neighbouring frames; the palm stays on the goal through
    // the settle (timing.settle_s at the end). The default leaves the frames
    // as they are.
    virtual Status push_apart(std::vector<PoseVector>& /*frames*/, double /*fps*/,
                              const ReachTiming& /*timing*/) {
        return {};
    }
    // The head and free arm of every frame but the first set as the ground
    // truth sets them over its reaching body (core/generate/body_language.hpp:
    // the gaze leads and turns toward the goal, the free arm hangs or swings
    // clear of the body), frame f at t = f / fps. The default leaves the frames.
    virtual Status set_body_language(std::vector<PoseVector>& /*frames*/, double /*fps*/,
                                     const ReachTiming& /*timing*/) {
        return {};
    }
};

// Makes the corrector of one request; called from several threads at once.
using CorrectorFactory = std::function<Result<std::unique_ptr<MotionCorrector>>(
    const Skeleton& skeleton, const ReachParams& params)>;

struct SynthesisParams {
    double fps = 30;
    bool post_process = true;    // on by default; applied when a corrector factory is given
    CorrectorFactory corrector;  // empty: no correction (residuals after = before)
    int path_samples = 64;       // spline samples for the palm path length

    Status validate() const;
};

// How far a motion is from its request.
struct SynthesisResiduals {
    double hand_position_m = NAN;    // palm centre to goal at the last frame
    double hand_rotation_rad = NAN;  // RightHand to goal rotation at the last frame
    double foot_slide_m = NAN;       // largest heel or toe-tip displacement from the start frame
};

struct SynthesizedMotion {
    Motion motion;  // source kNetwork; metrics hold the residuals after post-processing
    SynthesisResiduals before, after;
    bool post_processed = false;
};

// Motions for a batch of requests, evaluated through the chain at once.
Result<std::vector<SynthesizedMotion>> synthesize(const NetworkChain& chain,
                                                  std::span<const ReachParams> requests,
                                                  const SynthesisParams& params);

// The keyframes of one request from any source (the chain, a blend of
// example motions, core/blend), to be made a motion as the chain's are.
struct KeyframeRequest {
    ReachParams params;
    std::array<PoseVector, kKeyframeCount> keyframes;
    // The clip's duration, seconds; NaN: from the palm path length and the
    // velocity by clip_timing. Given, clip_timing's phases are scaled to it.
    double duration_s = NAN;
};

// The spline, timing, end anchoring and post-processing of synthesize on
// keyframes made elsewhere; the same bits as synthesize for the chain's.
Result<std::vector<SynthesizedMotion>> synthesize_keyframes(
    std::span<const KeyframeRequest> requests, const SynthesisParams& params);

// Any maker of motions for a batch of requests (the chain, a blending
// method, the generator), so evaluation and sweeps take any of them.
using MotionMaker = std::function<Result<std::vector<SynthesizedMotion>>(
    std::span<const ReachParams> requests, const SynthesisParams& params)>;

// The chain as a MotionMaker (it must outlive the maker).
MotionMaker chain_maker(const NetworkChain& chain);

// A clip's duration for its palm path length and reach velocity by the
// ground truth's own timing rule (core/generate/reach_timing.hpp: gaze lead,
// minimum jerk no faster than Fitts's law, settle), so synthesized clips
// spread their keyframes over the time the networks learnt.
ReachTiming clip_timing(double path_length_m, double velocity_mps);
double clip_duration_s(double path_length_m, double velocity_mps);

// The clip's ends held as the ground truth holds them, whatever the
// keyframes between do: every joint but the neck and head stays at the start
// pose (frames.front()) while the gaze leads (t < timing.lead_s) and is
// released over the first kDepartFraction of the hand's travel; every joint
// eases onto the end pose (frames.back()) over the last kArriveFraction of
// the travel and stays there through the settle. The weights are minimum-jerk
// ramps, so no joint's velocity jumps. Frame f is at t = f / fps.
inline constexpr double kDepartFraction = 0.25, kArriveFraction = 0.25;
void anchor_ends(std::vector<PoseVector>& frames, double fps, const ReachTiming& timing);

// The minimum-jerk position profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5
// (core/generate/min_jerk.hpp min_jerk_fraction, the generator's own).
double min_jerk_weight(double tau);

// The minimum-jerk ramp from 0 at t0_s to 1 at t1_s (0 before, 1 after).
double eased(double t_s, double t0_s, double t1_s);

// Blends the correction end_corrected vs frames.back() into every frame (at
// t = f / fps) with the weight eased(t, lead_s, lead_s + hand_s): nothing
// while the gaze leads, the whole correction once the hand arrives; the last
// frame becomes end_corrected.
void blend_end_correction(std::vector<PoseVector>& frames, const PoseVector& end_corrected,
                          double fps, const ReachTiming& timing);

}  // namespace reachdb::nn
