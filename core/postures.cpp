#include "core/postures.hpp"

#include <cmath>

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
    // Soft knees: the hip joints kKneeSlackM lower, each ankle still under
    // its hip and the feet flat. Thigh and shank lean alpha forward and beta
    // back from vertical (law of cosines in the triangle hip, knee, ankle).
    const double thigh = skeleton.offset_ls[kLeftLeg].norm();
    const double shank = skeleton.offset_ls[kLeftFoot].norm();
    const double d = thigh + shank - kKneeSlackM;
    const double alpha = std::acos((thigh * thigh + d * d - shank * shank) / (2 * thigh * d));
    const double beta = std::acos((shank * shank + d * d - thigh * thigh) / (2 * shank * d));
    pose.root_ws.y() -= kKneeSlackM;
    for (int up : {kLeftUpLeg, kRightUpLeg}) {
        pose.local[up] = axis_rotation(0, -alpha);            // hip flexion is -X
        pose.local[up + 1] = axis_rotation(0, alpha + beta);  // knee flexion is +X
        pose.local[up + 2] = axis_rotation(0, -beta);         // dorsiflexion: the foot flat
    }
    return pose;
}

}  // namespace reachdb
