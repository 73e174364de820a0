#include "core/forward_kinematics.hpp"

#include <catch2/catch.hpp>

#include "core/postures.hpp"

using namespace reachdb;

namespace {
constexpr double kEps = 1e-12;  // exact geometry, double precision
}

TEST_CASE("a 90 degree elbow puts the hand where geometry says", "[core][fk]") {
    const Skeleton s = *make_skeleton(1.80);
    Pose p = rest_pose(s);
    p.local[kRightForeArm] = axis_rotation(1, kPi / 2);  // flex: forearm to +Z
    const WorldPose w = forward_kinematics(s, p);
    const Vec3 elbow = w.position_ws[kRightForeArm];
    const double forearm = 0.146 * 1.80;
    CHECK((w.position_ws[kRightHand] - (elbow + Vec3(0, 0, forearm))).norm() < kEps);
    // The palm point turns with the hand: 0.42 hand lengths further along +Z.
    const Vec3 palm = palm_position_ws(s, w);
    CHECK(palm.z() == Approx(elbow.z() + forearm + kPalmFractionOfHand * 0.108 * 1.80));
    CHECK(palm.x() == Approx(elbow.x()));
}

TEST_CASE("rotating the root moves and turns the whole body", "[core][fk]") {
    const Skeleton s = *make_skeleton(1.70);
    Pose p = rest_pose(s);
    p.root_ws = Vec3(1, 0.9, 2);
    p.local[kHips] = axis_rotation(1, kPi);  // face -Z
    const WorldPose w = forward_kinematics(s, p);
    const WorldPose rest = forward_kinematics(s, rest_pose(s));
    for (int j = 0; j < kJointCount; ++j) {
        const Vec3 rel = rest.position_ws[j] - rest.position_ws[kHips];
        const Vec3 expected = p.root_ws + Vec3(-rel.x(), rel.y(), -rel.z());
        CHECK((w.position_ws[j] - expected).norm() < 1e-12);
    }
}

TEST_CASE("the centre of mass of the standing pose lies over the feet near the pelvis",
          "[core][fk]") {
    const Skeleton s = *make_skeleton(1.75);
    const WorldPose w = forward_kinematics(s, standing_pose(s));
    const Vec3 com = centre_of_mass_ws(s, w);
    // About 0.55 to 0.58 H for standing adults (Winter 4.1); symmetric in x.
    CHECK(com.y() / 1.75 > 0.53);
    CHECK(com.y() / 1.75 < 0.60);
    CHECK(std::abs(com.x()) < 1e-9);
    CHECK(com.z() > to_world(w, kRightFoot, s.heel_ls).z());
    CHECK(com.z() < to_world(w, kRightFoot, s.toe_tip_ls).z());
}
