#include "core/skeleton.hpp"

#include <catch2/catch.hpp>

#include "core/forward_kinematics.hpp"
#include "core/postures.hpp"

using namespace reachdb;

TEST_CASE("joints are stored depth first with parents before children", "[core][skeleton]") {
    CHECK(kJointParents[0] == -1);
    for (int j = 1; j < kJointCount; ++j) {
        CHECK(kJointParents[j] >= 0);
        CHECK(kJointParents[j] < j);
    }
    CHECK(joint_index("RightHand") == kRightHand);
    CHECK(joint_index("Pelvis") == -1);
    for (int j = 0; j < kJointCount; ++j) CHECK(kMirrorJoint[kMirrorJoint[j]] == j);
}

TEST_CASE("heights outside 1.40 to 2.10 m are refused with the value", "[core][skeleton]") {
    for (double bad : {1.39, 2.11, 0.0, -1.0, double(NAN), double(INFINITY)}) {
        auto s = make_skeleton(bad);
        REQUIRE_FALSE(s.ok());
        CHECK_THAT(s.error().message, Catch::Contains("1.4") && Catch::Contains("2.1"));
    }
    CHECK(make_skeleton(1.40).ok());
    CHECK(make_skeleton(2.10).ok());
}

TEST_CASE("landmarks follow Drillis and Contini ratios", "[core][skeleton]") {
    // The ratios are exact by construction; 1e-9 m is float-free rounding.
    constexpr double kEps = 1e-9;
    for (double h : {1.5, 1.8, 2.0}) {
        const Skeleton s = *make_skeleton(h);
        const WorldPose t = forward_kinematics(s, rest_pose(s));
        CHECK(t.position_ws[kRightLeg].y() == Approx(0.285 * h).margin(kEps));
        CHECK(t.position_ws[kRightFoot].y() == Approx(0.039 * h).margin(kEps));
        CHECK((t.position_ws[kRightForeArm] - t.position_ws[kRightArm]).norm() ==
              Approx(0.186 * h).margin(kEps));
        CHECK((t.position_ws[kRightHand] - t.position_ws[kRightForeArm]).norm() ==
              Approx(0.146 * h).margin(kEps));
        CHECK(to_world(t, kHead, s.end_site_ls[kHead]).y() == Approx(h).margin(kEps));
        // Facing +Z with the left side along +X; heels and toes on the floor.
        CHECK(t.position_ws[kLeftHand].x() > 0);
        CHECK(t.position_ws[kRightHand].x() < 0);
        CHECK(t.position_ws[kLeftToeBase].z() > t.position_ws[kLeftFoot].z());
        CHECK(to_world(t, kLeftFoot, s.heel_ls).y() == Approx(0).margin(kEps));
        CHECK(to_world(t, kRightFoot, s.toe_tip_ls).y() == Approx(0).margin(kEps));
        CHECK(to_world(t, kRightToeBase, s.end_site_ls[kRightToeBase]).y() ==
              Approx(0).margin(kEps));
    }
}

TEST_CASE("the standing pose has the arms at the sides and the feet on the floor",
          "[core][skeleton]") {
    const Skeleton s = *make_skeleton(1.75);
    const WorldPose w = forward_kinematics(s, standing_pose(s));
    // Hands hang below the hips, beside the thighs, mirror images of each other.
    CHECK(w.position_ws[kRightHand].y() < w.position_ws[kHips].y());
    CHECK(w.position_ws[kRightHand].x() < w.position_ws[kRightUpLeg].x());
    CHECK(
        (w.position_ws[kLeftHand] - Vec3(-1, 1, 1).cwiseProduct(w.position_ws[kRightHand])).norm() <
        1e-9);
    CHECK(w.position_ws[kRightHand].z() > 0);  // bent elbows bring the hands forward
    CHECK(to_world(w, kRightFoot, s.heel_ls).y() == Approx(0).margin(1e-9));
}
