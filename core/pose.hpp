#pragma once
// A pose of the humanoid and its 91-float vector; the 100-float network
// input. The one place where these layouts are defined (documented in docs/conventions.md).
#include <array>
#include <span>

#include "core/math.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

struct Pose {
    Vec3 root_ws = Vec3::Zero();  // Hips position, world space, metres
    // Local rotation of each joint relative to its parent's frame; the Hips
    // entry is its world rotation. Identity everywhere is the T-pose.
    std::array<Quat, kJointCount> local;

    Pose() { local.fill(Quat::Identity()); }
};

// Pose vector layout.
inline constexpr int kPoseDims = 3 + 4 * kJointCount;                       // 91
inline constexpr int kPoseRootIndex = 0;                                    // x, y, z
inline constexpr int joint_quat_index(int joint) { return 3 + 4 * joint; }  // w, x, y, z
using PoseVector = std::array<float, kPoseDims>;

// Quaternions are written normalised with w >= 0.
PoseVector pack_pose(const Pose& pose);
// Fails on a non-finite entry or a quaternion too far from unit length;
// quaternions within tolerance are renormalised.
Result<Pose> unpack_pose(std::span<const float> vector);

// Reach parameters: what a reach motion is asked to do.
struct ReachParams {
    double height_m = 1.75;
    double velocity_mps = 1.2;         // peak speed of the hand
    Vec3 goal_ws = Vec3::Zero();       // palm centre at the end, start frame, metres
    Quat goal_rot = Quat::Identity();  // RightHand world rotation at the end

    Status validate() const;
};

inline constexpr double kMinSpeedMps = 0.05;
inline constexpr double kMaxSpeedMps = 5.0;

// Network input layout: pose, then the reach parameters.
inline constexpr int kInputHeightIndex = kPoseDims;       // 91
inline constexpr int kInputSpeedIndex = kPoseDims + 1;    // 92
inline constexpr int kInputGoalPosIndex = kPoseDims + 2;  // 93..95
inline constexpr int kInputGoalRotIndex = kPoseDims + 5;  // 96..99 (w, x, y, z)
inline constexpr int kInputDims = kPoseDims + 9;          // 100
using NetworkInput = std::array<float, kInputDims>;

NetworkInput pack_network_input(const PoseVector& pose, const ReachParams& params);

}  // namespace reachdb
