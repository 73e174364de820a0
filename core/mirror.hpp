#pragma once
// The mirror image of poses, reach parameters and motions across the body's
// sagittal plane x = 0 (the character faces +Z, its left is +X). Every solver
// and network makes right-hand reaches; a left-hand reach is the mirror image
// of the right-hand reach toward the mirrored goal.
//
// With M = diag(-1, 1, 1), a world position p becomes M p and a world
// rotation R becomes M R M (a proper rotation again): the quaternion
// (w, x, y, z) becomes (w, x, -y, -z). The skeleton's left offsets are the
// mirrored right ones (core/skeleton.cpp), so mirroring every local rotation
// the same way and swapping Left* and Right* joints mirrors the whole pose.
#include "core/motion.hpp"
#include "core/pose.hpp"

namespace reachdb {

// M p: the reflection of a world point across x = 0.
Vec3 mirror_point(const Vec3& p);
// M R M: a rotation (world or local) seen in the mirror.
Quat mirror_rotation(const Quat& q);

Pose mirror_pose(const Pose& pose);
PoseVector mirror_pose(const PoseVector& pose);

// The goal mirrored: position x -> -x and the hand's world rotation M R M.
// The right hand's rest frame (identity, fingers along -X) maps onto the left
// hand's rest frame (identity, fingers along +X), so a right-hand goal
// rotation becomes the left hand's goal rotation. Height and speed stay.
ReachParams mirror_params(const ReachParams& params);

// Params, keyframes and frames mirrored, the hand flipped. The metrics stay:
// every one of them (errors, clearance, slide, limits, COM margin, jerk,
// straightness) is a distance or an angle, which the reflection keeps, and the
// skeleton, capsules and joint limits are left-right symmetric.
Motion mirror_motion(const Motion& motion);

}  // namespace reachdb
