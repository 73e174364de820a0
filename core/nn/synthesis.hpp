#pragma once
// Reach motions from the network chain (paper, Figure 1): a batch of reach
// parameters -> chained evaluation from the standing start pose -> cubic
// B-spline through the 11 keyframes -> dense frames at the requested fps.
// The duration follows from the synthesised palm path length L and the
// requested peak speed v by the minimum-jerk rule T = 1.875 L / v (Flash &
// Hogan 1985; shared/reference/human-body.md, "Reach kinematics").
// Post-processing (paper, section 2.3: "can be further post-processed using
// inverse kinematics") projects every frame into the joint ranges, corrects
// the end pose so the palm meets the goal, blends that correction in over
// the motion with the minimum-jerk weight so nothing pops, re-plants the feet
// in every frame and pushes self-colliding frames apart.
#include <functional>
#include <memory>
#include <span>
#include <vector>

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
    // out over the neighbouring frames; the last frame's palm stays on the
    // goal. The default leaves the frames as they are.
    virtual Status push_apart(std::vector<PoseVector>& /*frames*/, double /*fps*/) { return {}; }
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

// A clip's duration for its palm path length and reach velocity by the
// ground truth's own timing rule (core/generate/reach_timing.hpp: gaze lead,
// minimum jerk no faster than Fitts's law, settle), so synthesized clips
// spread their keyframes over the time the networks learnt.
double clip_duration_s(double path_length_m, double velocity_mps);

// The minimum-jerk position profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5
// (core/generate/min_jerk.hpp min_jerk_fraction, the generator's own).
double min_jerk_weight(double tau);

// Blends the correction end_corrected vs frames.back() into every frame with
// the weight min_jerk_weight(f / (n - 1)): the first frame is unchanged, the
// last becomes end_corrected.
void blend_end_correction(std::vector<PoseVector>& frames, const PoseVector& end_corrected);

}  // namespace reachdb::nn
