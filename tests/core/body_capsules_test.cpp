#include "core/body_capsules.hpp"

#include <catch2/catch.hpp>

#include "core/postures.hpp"

using namespace reachdb;

TEST_CASE("segment distance handles crossing, parallel and point segments", "[core][capsules]") {
    CHECK(segment_distance(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 1), Vec3(0, 1, 1)) ==
          Approx(1.0));
    CHECK(segment_distance(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 2, 0), Vec3(1, 2, 0)) ==
          Approx(2.0));
    CHECK(segment_distance(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(3, 0, 0), Vec3(4, 0, 0)) ==
          Approx(2.0));
    CHECK(segment_distance(Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(0, 0, 1), Vec3(2, 0, 1)) ==
          Approx(1.0));
}

TEST_CASE("rest and standing poses keep clear of themselves", "[core][capsules]") {
    for (double h : {1.4, 1.75, 2.1}) {
        const Skeleton s = *make_skeleton(h);
        const BodyCapsules body = make_body_capsules(s);
        CHECK(min_clearance(body, forward_kinematics(s, rest_pose(s))).distance_m > 0.01 * h);
        CHECK(min_clearance(body, forward_kinematics(s, standing_pose(s))).distance_m > 0.005 * h);
    }
}

TEST_CASE("an arm folded through the chest is a collision with the torso", "[core][capsules]") {
    const Skeleton s = *make_skeleton(1.75);
    const BodyCapsules body = make_body_capsules(s);
    Pose p = standing_pose(s);
    // Upper arm forward, elbow fully bent across: the forearm crosses the chest.
    p.local[kRightArm] = axis_rotation(1, deg_to_rad(90));
    p.local[kRightForeArm] = axis_rotation(1, deg_to_rad(150));
    const Clearance c = min_clearance(body, forward_kinematics(s, p));
    CHECK(c.distance_m < 0);
    const int arm_joints[] = {kRightArm, kRightForeArm, kRightHand};
    const Clearance arm = min_clearance_involving(body, forward_kinematics(s, p), arm_joints);
    CHECK(arm.distance_m == Approx(c.distance_m));
    const int joint_a = body.capsules[arm.capsule_a].joint;
    const int joint_b = body.capsules[arm.capsule_b].joint;
    CHECK((joint_a == kRightForeArm || joint_b == kRightForeArm || joint_a == kRightHand ||
           joint_b == kRightHand));
}
