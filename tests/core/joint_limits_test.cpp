#include "core/joint_limits.hpp"

#include <catch2/catch.hpp>
#include <random>

#include "core/postures.hpp"

using namespace reachdb;

TEST_CASE("rest and standing poses are inside every joint range", "[core][limits]") {
    const Skeleton s = *make_skeleton(1.75);
    CHECK(limit_violation(rest_pose(s)).joint == -1);
    CHECK(limit_violation(standing_pose(s)).joint == -1);
}

TEST_CASE("the elbow bends one way up to 150 degrees", "[core][limits]") {
    // Right elbow flexion is +Y; the left one is mirrored (-Y).
    CHECK(limit_violation_rad(kRightForeArm, axis_rotation(1, deg_to_rad(140))) == 0);
    CHECK(limit_violation_rad(kRightForeArm, axis_rotation(1, deg_to_rad(-20))) ==
          Approx(deg_to_rad(20)));
    CHECK(limit_violation_rad(kRightForeArm, axis_rotation(1, deg_to_rad(170))) ==
          Approx(deg_to_rad(20)));
    CHECK(limit_violation_rad(kLeftForeArm, axis_rotation(1, deg_to_rad(-140))) == 0);
    CHECK(limit_violation_rad(kLeftForeArm, axis_rotation(1, deg_to_rad(140))) > 0);
    // The knee is a hinge: no sideways bend.
    CHECK(limit_violation_rad(kLeftLeg, axis_rotation(2, deg_to_rad(10))) ==
          Approx(deg_to_rad(10)));
}

TEST_CASE("every joint has ordered limits, mirrored left to right", "[core][limits]") {
    for (int j = 0; j < kJointCount; ++j) {
        const JointLimits& l = joint_limits(j);
        CHECK(is_valid_order(l.order));
        for (int a = 0; a < 3; ++a) CHECK(l.min_rad[a] <= l.max_rad[a]);
        const JointLimits& m = joint_limits(kMirrorJoint[j]);
        CHECK(m.order == l.order);
        for (int a = 0; a < 3; ++a) {
            if (l.order[a] == 0) {
                CHECK(m.min_rad[a] == l.min_rad[a]);
            } else {
                CHECK(m.min_rad[a] == -l.max_rad[a]);
            }
        }
    }
}

TEST_CASE("clamping brings any rotation inside the range and keeps inside ones", "[core][limits]") {
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0, 1);
    for (int i = 0; i < 300; ++i) {
        const int joint = i % kJointCount;
        const Quat q = Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
        const Quat c = clamp_to_limits(joint, q);
        CHECK(limit_violation_rad(joint, c) < 1e-9);
        if (limit_violation_rad(joint, q) == 0) CHECK(c.angularDistance(q) < 1e-9);
    }
}
