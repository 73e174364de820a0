#pragma once
// World transforms of every joint from a pose: one loop over the flat,
// depth-first joint array.
#include <array>

#include "core/pose.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

struct WorldPose {
    std::array<Vec3, kJointCount> position_ws;  // joint origins, metres
    std::array<Quat, kJointCount> rotation_ws;  // joint frames
};

WorldPose forward_kinematics(const Skeleton& skeleton, const Pose& pose);

// A point given in a joint's frame, in world space.
inline Vec3 to_world(const WorldPose& world, int joint, const Vec3& point_ls) {
    return world.position_ws[joint] + world.rotation_ws[joint] * point_ls;
}

// The reach point: the right palm centre (the RightHand end site), world space.
inline Vec3 palm_position_ws(const Skeleton& skeleton, const WorldPose& world) {
    return to_world(world, kRightHand, skeleton.end_site_ls[kRightHand]);
}

// The reach orientation: the RightHand frame in world space. Identity is the
// T-pose hand: fingers along -X, palm facing -Y, thumb toward +Z.
inline Quat palm_rotation_ws(const WorldPose& world) { return world.rotation_ws[kRightHand]; }

// The point between the eyes (Skeleton::mid_eye_ls), world space.
inline Vec3 mid_eye_ws(const Skeleton& skeleton, const WorldPose& world) {
    return to_world(world, kHead, skeleton.mid_eye_ls);
}

// The way the face points: the Head frame's +Z (forward in the T-pose), world space.
inline Vec3 head_forward_ws(const WorldPose& world) {
    return world.rotation_ws[kHead] * Vec3::UnitZ();
}

// Whole-body centre of mass from Dempster's segment masses (Winter Table 4.1).
Vec3 centre_of_mass_ws(const Skeleton& skeleton, const WorldPose& world);

}  // namespace reachdb
