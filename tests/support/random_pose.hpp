#pragma once
// Seeded random poses of the humanoid within its joint limits, for tests.
#include <random>

#include "core/joint_limits.hpp"
#include "core/postures.hpp"

namespace reachdb::testing {

// Every joint at uniformly drawn angles inside its range (core/joint_limits),
// the root displaced up to root_range_m in x and z and turned freely about Y.
inline Pose random_pose_within_limits(const Skeleton& skeleton, std::mt19937& rng,
                                      double root_range_m = 0.5) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Pose pose = rest_pose(skeleton);
    for (int j = 0; j < kJointCount; ++j) {
        const JointLimits& l = joint_limits(j);
        EulerAngles a;
        for (int i = 0; i < 3; ++i) a[i] = l.min_rad[i] + unit(rng) * (l.max_rad[i] - l.min_rad[i]);
        pose.local[j] = quat_from_euler(a, l.order);
    }
    pose.local[kHips] = axis_rotation(1, (2 * unit(rng) - 1) * kPi) * pose.local[kHips];
    pose.root_ws += Vec3((2 * unit(rng) - 1) * root_range_m, 0.1 * (2 * unit(rng) - 1),
                         (2 * unit(rng) - 1) * root_range_m);
    return pose;
}

}  // namespace reachdb::testing
