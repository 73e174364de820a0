#include "core/postures.hpp"

namespace reachdb {

namespace {
// Arms hang 10 degrees out from vertical (clear of the torso capsules) with
// the elbows bent 12 degrees, as in relaxed standing.
constexpr double kArmDownDeg = 80.0;
constexpr double kElbowBendDeg = 12.0;
}  // namespace

Pose rest_pose(const Skeleton& skeleton) {
    Pose pose;
    pose.root_ws = skeleton.offset_ls[kHips];
    return pose;
}

Pose standing_pose(const Skeleton& skeleton) {
    Pose pose = rest_pose(skeleton);
    // Right arm points along -X: +Z lowers it, +Y bends the elbow forward.
    // The left side is the mirror image (angles about Y and Z negated).
    pose.local[kRightArm] = axis_rotation(2, deg_to_rad(kArmDownDeg));
    pose.local[kRightForeArm] = axis_rotation(1, deg_to_rad(kElbowBendDeg));
    pose.local[kLeftArm] = axis_rotation(2, -deg_to_rad(kArmDownDeg));
    pose.local[kLeftForeArm] = axis_rotation(1, -deg_to_rad(kElbowBendDeg));
    return pose;
}

}  // namespace reachdb
