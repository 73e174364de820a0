#pragma once
// The two reference poses of the humanoid.
#include "core/pose.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

// T-pose: every local rotation identity, arms along +-X, palms down. The
// rest pose written to file exports.
Pose rest_pose(const Skeleton& skeleton);

// Relaxed standing knees: the hip joints stand this far below their
// straight-leg height, so the knees are flexed a few degrees (about 8 deg at
// 1.8 m), not locked. It is also the legs' soft zone (plant_legs,
// core/generate/reach_body.hpp): the standing legs are its fixed point, so
// soft planting leaves the standing pose as it is.
inline constexpr double kKneeSlackM = 0.002;

// Natural standing start of every reach: arms relaxed at the sides, palms
// toward the thighs, elbows slightly bent, knees soft (kKneeSlackM), feet
// flat on y = 0.
Pose standing_pose(const Skeleton& skeleton);

}  // namespace reachdb
