#include "core/pose.hpp"

#include <catch2/catch.hpp>
#include <random>

#include "core/postures.hpp"

using namespace reachdb;

namespace {
Pose random_pose(std::mt19937& rng) {
    std::normal_distribution<double> n(0, 1);
    Pose p;
    p.root_ws = Vec3(n(rng), n(rng), n(rng));
    for (auto& q : p.local) q = Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
    return p;
}
}  // namespace

TEST_CASE("the pose vector layout is root then one w,x,y,z quaternion per joint", "[core][pose]") {
    STATIC_REQUIRE(kPoseDims == 91);
    STATIC_REQUIRE(kInputDims == 100);
    STATIC_REQUIRE(joint_quat_index(kHips) == 3);
    STATIC_REQUIRE(joint_quat_index(kRightHand) == 3 + 4 * 13);
    STATIC_REQUIRE(joint_quat_index(kRightToeBase) == 87);
    STATIC_REQUIRE(kInputHeightIndex == 91 && kInputSpeedIndex == 92);
    STATIC_REQUIRE(kInputGoalPosIndex == 93 && kInputGoalRotIndex == 96);

    Pose p;
    p.root_ws = Vec3(0.1, 0.9, -0.2);
    p.local[kRightForeArm] = Quat(Eigen::AngleAxisd(0.5, Vec3::UnitY()));
    const PoseVector v = pack_pose(p);
    CHECK(v[0] == Approx(0.1f));
    CHECK(v[1] == Approx(0.9f));
    CHECK(v[2] == Approx(-0.2f));
    const int e = joint_quat_index(kRightForeArm);
    CHECK(v[e] == Approx(std::cos(0.25)));      // w
    CHECK(v[e + 1] == 0.0f);                    // x
    CHECK(v[e + 2] == Approx(std::sin(0.25)));  // y
    CHECK(v[e + 3] == 0.0f);                    // z
    CHECK(v[joint_quat_index(kHips)] == 1.0f);

    ReachParams r{1.8, 1.2, Vec3(0.3, 1.1, 0.4), Quat(0, 1, 0, 0)};
    const NetworkInput in = pack_network_input(v, r);
    CHECK(in[90] == v[90]);
    CHECK(in[91] == Approx(1.8f));
    CHECK(in[92] == Approx(1.2f));
    CHECK(in[95] == Approx(0.4f));
    CHECK(in[96] == 0.0f);
    CHECK(in[97] == 1.0f);
}

TEST_CASE("pack and unpack round trip with canonical w >= 0", "[core][pose]") {
    std::mt19937 rng(5);
    for (int i = 0; i < 50; ++i) {
        const Pose p = random_pose(rng);
        const PoseVector v = pack_pose(p);
        for (int j = 0; j < kJointCount; ++j) CHECK(v[joint_quat_index(j)] >= 0.0f);
        const Pose back = *unpack_pose(v);
        CHECK((back.root_ws - p.root_ws).norm() < 1e-6);
        // float storage: 1e-6 rad is a few float ulps of a unit quaternion
        for (int j = 0; j < kJointCount; ++j)
            CHECK(back.local[j].angularDistance(p.local[j]) < 1e-6);
        const PoseVector again = pack_pose(back);
        for (int k = 0; k < kPoseDims; ++k) CHECK(std::abs(again[k] - v[k]) < 1e-6f);
    }
}

TEST_CASE("bad pose vectors and reach parameters are refused", "[core][pose]") {
    PoseVector v = pack_pose(Pose{});
    v[joint_quat_index(kNeck) + 1] = 0.5f;
    CHECK_THAT(unpack_pose(v).error().message, Catch::Contains("Neck"));
    v = pack_pose(Pose{});
    v[4] = NAN;
    CHECK_THAT(unpack_pose(v).error().message, Catch::Contains("entry 4"));
    CHECK_FALSE(unpack_pose(std::span<const float>(v.data(), 90)).ok());

    ReachParams good;
    CHECK(good.validate().ok());
    ReachParams r = good;
    r.velocity_mps = -1;
    CHECK_THAT(r.validate().error().message, Catch::Contains("-1") && Catch::Contains("velocity"));
    r = good;
    r.goal_ws.x() = NAN;
    CHECK_THAT(r.validate().error().message, Catch::Contains("goal position"));
    r = good;
    r.height_m = 3;
    CHECK_THAT(r.validate().error().message, Catch::Contains("height 3"));
    r = good;
    r.goal_rot = Quat(2, 0, 0, 0);
    CHECK_THAT(r.validate().error().message, Catch::Contains("unit quaternion"));
}
