#pragma once
// Synthesized motions against the ground truth of the same parameters: for
// each held-out ground-truth motion, the chain synthesizes a motion for its
// parameters, measured as the generator measures its own (core/generate
// motion_metrics) plus the mean joint position error against the ground
// truth, before and after the IK post-processing.
//
// Joint position error: both motions are compared at the 11 keyframe times
// t = k/10 of their own duration (equal normalised time; the durations
// differ). The ground truth's keyframes are exactly those poses; the
// synthesized motion's dense frames are sampled at frame k/10 * (n - 1),
// joint world positions interpolated linearly between the two nearest frames.
// The error is the mean over those 11 times and the 22 joints of the
// distance between the joint origins, world space. A ground truth with
// dense frames (made afresh by the generator) is sampled the same way as
// the synthesized motion, so a motion scores exactly zero against itself.
//
// Pose MSE: the network's definition (chain_evaluation.hpp: the mean squared
// error of the 91-float pose vector, raw units) on the motion as delivered:
// at the 10 keyframe times t = k/10, k = 1..10, the synthesized pose is the
// dense frames' component-wise linear interpolation (the ground truth's
// too when it has dense frames), each joint quaternion first put in the
// ground truth's hemisphere (q and -q are one rotation).
#include <functional>
#include <span>

#include "core/nn/synthesis.hpp"

namespace reachdb::nn {

struct SynthesisEvaluationParams {
    double fps = 30;  // dense frames of the synthesized motions
    // The generator's self-collision margin (GenerateOptions::clearance_margin_m):
    // a motion whose smallest capsule clearance is below it collides.
    double clearance_margin_m = 0.005;
    // A joint beyond its range by more than this counts as a violation:
    // 0.1 degree, above float rounding of a quaternion (~1e-6 rad) and the
    // generator's leg tolerance, small next to any visible over-bend.
    double limit_tolerance_rad = 1.745e-3;
    int batch = 512;  // motions synthesized at once
    // Called after each batch with the motions made in it (progress lines);
    // once per batch before and once after the IK correction.
    std::function<void(std::size_t motions)> on_batch;

    Status validate() const;
};

// A figure over motions (percentiles by rank, nearest-rank method).
struct Spread {
    double mean = NAN, min = NAN, p5 = NAN, p95 = NAN, max = NAN;
};

struct MotionErrorSummary {
    long motions = 0;  // measured
    long failed = 0;   // synthesis or post-processing refused
    Spread hand_position_m, hand_rotation_rad, joint_position_m, foot_slide_m, min_clearance_m,
        limit_violation_rad, pose_mse, jerk_mps3;
    double seconds_per_motion = NAN;    // wall time making the motions (with the corrector if any)
    double collision_rate = NAN;        // share of motions with min clearance < margin
    double limit_violation_rate = NAN;  // share of motions with a violation > tolerance
    // Naturalness (core/generate/naturalness.hpp, issue 13). The ground
    // truth's reference has the figures its stored metrics hold (head-goal
    // angle, end speed); the others need its dense frames and stay NaN.
    Spread head_goal_angle_rad, end_hand_speed_mps, end_drift_m, knee_first_step_rad;
    double gaze_leads_rate = NAN;        // the head starts turning before the hand moves
    double trunk_toward_rate = NAN;      // of the leans > 5 deg: toward the goal
    double free_arm_natural_rate = NAN;  // hanging or in counter-motion in every frame
};

struct SynthesisEvaluation {
    MotionErrorSummary before;        // the chain and spline alone
    MotionErrorSummary after;         // with the corrector (motions = 0 when none)
    MotionErrorSummary ground_truth;  // the ground truth's own stored metrics, for reference
};

// `truth` are ground-truth motions with keyframes, params and metrics (dense
// frames are not needed). An empty corrector skips the `after` figures.
Result<SynthesisEvaluation> evaluate_synthesis(const NetworkChain& chain,
                                               std::span<const Motion> truth,
                                               const CorrectorFactory& corrector,
                                               const SynthesisEvaluationParams& params);

// The same for any maker of motions (a blending method, the generator).
Result<SynthesisEvaluation> evaluate_synthesis(const MotionMaker& maker,
                                               std::span<const Motion> truth,
                                               const CorrectorFactory& corrector,
                                               const SynthesisEvaluationParams& params);

}  // namespace reachdb::nn
