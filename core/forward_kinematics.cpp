#include "core/forward_kinematics.hpp"

namespace reachdb {

WorldPose forward_kinematics(const Skeleton& skeleton, const Pose& pose) {
    WorldPose w;
    for (int j = 0; j < kJointCount; ++j) {
        const int parent = kJointParents[j];
        if (parent < 0) {
            w.position_ws[j] = pose.root_ws;
            w.rotation_ws[j] = pose.local[j];
        } else {
            w.position_ws[j] =
                w.position_ws[parent] + w.rotation_ws[parent] * skeleton.offset_ls[j];
            w.rotation_ws[j] = w.rotation_ws[parent] * pose.local[j];
        }
    }
    return w;
}

namespace {
struct Segment {
    int from, to;              // joints; to < 0 means the end site of `from`
    double mass_fraction;      // of body mass
    double com_from_proximal;  // fraction of from->to (of from->end site when to < 0)
};
// The hand's centre of mass lies 0.506 hand lengths from the wrist; the end
// site (palm centre) lies kPalmFractionOfHand of a hand length from it.
constexpr double kHandComFromWrist = 0.506 / kPalmFractionOfHand;
// Dempster (1955) via Winter Table 4.1. The trunk (0.497) is split over the
// four torso segments by length; head and neck 0.081.
constexpr Segment kSegments[] = {
    {kHips, kSpine, 0.497 * 0.25, 0.5},        {kSpine, kSpine1, 0.497 * 0.25, 0.5},
    {kSpine1, kSpine2, 0.497 * 0.25, 0.5},     {kSpine2, kNeck, 0.497 * 0.25, 0.5},
    {kNeck, kHead, 0.081 * 0.3, 0.5},          {kHead, -1, 0.081 * 0.7, 0.5},
    {kLeftArm, kLeftForeArm, 0.028, 0.436},    {kRightArm, kRightForeArm, 0.028, 0.436},
    {kLeftForeArm, kLeftHand, 0.016, 0.430},   {kRightForeArm, kRightHand, 0.016, 0.430},
    {kLeftHand, -1, 0.006, kHandComFromWrist}, {kRightHand, -1, 0.006, kHandComFromWrist},
    {kLeftUpLeg, kLeftLeg, 0.100, 0.433},      {kRightUpLeg, kRightLeg, 0.100, 0.433},
    {kLeftLeg, kLeftFoot, 0.0465, 0.433},      {kRightLeg, kRightFoot, 0.0465, 0.433},
    {kLeftFoot, kLeftToeBase, 0.0145, 0.5},    {kRightFoot, kRightToeBase, 0.0145, 0.5},
};
}  // namespace

Vec3 centre_of_mass_ws(const Skeleton& skeleton, const WorldPose& world) {
    Vec3 sum = Vec3::Zero();
    double mass = 0;
    for (const Segment& s : kSegments) {
        const Vec3 a = world.position_ws[s.from];
        const Vec3 b = s.to >= 0 ? world.position_ws[s.to]
                                 : to_world(world, s.from, skeleton.end_site_ls[s.from]);
        sum += s.mass_fraction * (a + s.com_from_proximal * (b - a));
        mass += s.mass_fraction;
    }
    return sum / mass;
}

}  // namespace reachdb
