#pragma once
// The two reference poses of the humanoid.
#include "core/pose.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

// T-pose: every local rotation identity, arms along +-X, palms down. The
// rest pose written to file exports.
Pose rest_pose(const Skeleton& skeleton);

// Natural standing start of every reach: arms relaxed at the sides, palms
// toward the thighs, elbows slightly bent, feet flat on y = 0.
Pose standing_pose(const Skeleton& skeleton);

}  // namespace reachdb
