#pragma once
// The reachdb humanoid: 22 joints with Mixamo-style names, stored flat in
// depth-first order (parent index < child index) so forward kinematics is
// one loop. Offsets are the T-pose: every local rotation identity, the
// character standing at the origin facing +Z, its left along +X.
#include <array>
#include <string_view>

#include "core/math.hpp"
#include "core/result.hpp"

namespace reachdb {

inline constexpr int kJointCount = 22;

// One row per limb, as the hierarchy reads.
// clang-format off
enum Joint : int {
    kHips, kSpine, kSpine1, kSpine2, kNeck, kHead,
    kLeftShoulder, kLeftArm, kLeftForeArm, kLeftHand,
    kRightShoulder, kRightArm, kRightForeArm, kRightHand,
    kLeftUpLeg, kLeftLeg, kLeftFoot, kLeftToeBase,
    kRightUpLeg, kRightLeg, kRightFoot, kRightToeBase,
};

inline constexpr std::array<std::string_view, kJointCount> kJointNames = {
    "Hips", "Spine", "Spine1", "Spine2", "Neck", "Head",
    "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand",
    "RightShoulder", "RightArm", "RightForeArm", "RightHand",
    "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase",
    "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase",
};

// Parent of each joint, -1 for the root.
inline constexpr std::array<int, kJointCount> kJointParents = {
    -1, kHips, kSpine, kSpine1, kSpine2, kNeck,
    kSpine2, kLeftShoulder, kLeftArm, kLeftForeArm,
    kSpine2, kRightShoulder, kRightArm, kRightForeArm,
    kHips, kLeftUpLeg, kLeftLeg, kLeftFoot,
    kHips, kRightUpLeg, kRightLeg, kRightFoot,
};

// The mirror image of each joint across the sagittal plane (x = 0).
inline constexpr std::array<int, kJointCount> kMirrorJoint = {
    kHips, kSpine, kSpine1, kSpine2, kNeck, kHead,
    kRightShoulder, kRightArm, kRightForeArm, kRightHand,
    kLeftShoulder, kLeftArm, kLeftForeArm, kLeftHand,
    kRightUpLeg, kRightLeg, kRightFoot, kRightToeBase,
    kLeftUpLeg, kLeftLeg, kLeftFoot, kLeftToeBase,
};
// clang-format on

// Palm centre (the reach point) along the hand from the wrist, as a fraction
// of hand length (wrist to fingertip).
inline constexpr double kPalmFractionOfHand = 0.42;

inline constexpr double kMinHeightM = 1.40;
inline constexpr double kMaxHeightM = 2.10;

struct Skeleton {
    double height_m = 0;
    // Offset of each joint from its parent, in the parent's T-pose frame, metres.
    // For the root: the Hips position in the standing T-pose, world space.
    std::array<Vec3, kJointCount> offset_ls;
    // End Sites of the leaf joints (Head, hands, toes), in the leaf's frame.
    // The RightHand end site is the reach point: the palm centre.
    std::array<Vec3, kJointCount> end_site_ls;
    // Ankle (Foot joint) to the heel and to the toe tip on the ground, Foot frame.
    Vec3 heel_ls, toe_tip_ls;
    // The point between the eyes, Head frame (whose +Z faces forward in the
    // T-pose): where gaze lines start.
    Vec3 mid_eye_ls;
};

// The humanoid for a body height, segment lengths scaled by the Drillis &
// Contini ratios (Winter, Biomechanics and Motor Control of Human Movement,
// Fig. 4.1). Heights outside [kMinHeightM, kMaxHeightM] are an error.
Result<Skeleton> make_skeleton(double height_m);

bool is_leaf(int joint);

// Index of a joint name, -1 when unknown.
int joint_index(std::string_view name);

}  // namespace reachdb
