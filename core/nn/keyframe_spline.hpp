#pragma once
// A cubic B-spline through the 11 keyframes of a motion (paper, section 2.2:
// "a spline interpolation is applied using cubic B-splines"), evaluated to
// dense frames. Keyframe k sits at u = k / 10 (the keyframes are equidistant
// in time), so u is normalised time. Quaternion components are interpolated
// as coordinates: each joint's keyframes are first put in one hemisphere
// (q and -q are the same rotation, but the straight path between them passes
// through zero), and every evaluated quaternion is renormalised to w >= 0.
#include <span>
#include <unsupported/Eigen/Splines>
#include <vector>

#include "core/motion.hpp"

namespace reachdb::nn {

using PoseSpline = Eigen::Spline<double, kPoseDims, 3>;

struct KeyframeSpline {
    PoseSpline spline;
};

// Interpolating spline (Eigen::SplineFitting::Interpolate) through kKeyframeCount keyframes.
Result<KeyframeSpline> fit_keyframe_spline(std::span<const PoseVector> keyframes);

// The pose at normalised time u in [0, 1] (clamped).
PoseVector evaluate_pose(const KeyframeSpline& spline, double u);

// frame_count >= 2 poses at u = f / (frame_count - 1): the first is keyframe 0, the last keyframe 10.
std::vector<PoseVector> sample_frames(const KeyframeSpline& spline, int frame_count);

}  // namespace reachdb::nn
