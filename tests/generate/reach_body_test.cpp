#include "core/generate/reach_body.hpp"

#include <catch2/catch.hpp>

#include "core/joint_limits.hpp"

using namespace reachdb;

namespace {
constexpr double kPoseTolM = 1e-9;  // the same pose rebuilt: rounding only
constexpr double kFootTolM = 1e-7;  // the leg solve is exact up to its stretch slack
}  // namespace

TEST_CASE("the standing configuration reproduces the standing pose", "[generate][body]") {
    const ReachBody body = *make_reach_body(1.75);
    CHECK((body.lower.array() <= body.standing_config.array()).all());
    CHECK((body.standing_config.array() <= body.upper.array()).all());
    const BodyState st = pose_body(body, body.standing_config);
    CHECK(st.feet_planted);
    for (int j = 0; j < kJointCount; ++j)
        CHECK((st.world.position_ws[j] - body.standing_world.position_ws[j]).norm() < 1e-6);
    CHECK((palm_position_ws(body.skeleton, st.world) -
           palm_position_ws(body.skeleton, body.standing_world))
              .norm() < kPoseTolM + 1e-6);
}

TEST_CASE("a lowered, turned pelvis keeps both feet where they stand", "[generate][body]") {
    const ReachBody body = *make_reach_body(1.6);
    ActiveConfig q = body.standing_config;
    q[kDofRoot + 1] = -0.04;           // drop
    q[kDofRoot + 2] = -0.05;           // hips back
    q[kDofHips + 0] = deg_to_rad(15);  // yaw
    q[kDofHips + 1] = deg_to_rad(30);  // bend forward
    const BodyState st = pose_body(body, q);
    CHECK(st.feet_planted);
    const auto before = foot_contacts_ws(body, body.standing_world);
    const auto after = foot_contacts_ws(body, st.world);
    for (int c = 0; c < 4; ++c) CHECK((after[c] - before[c]).norm() < kFootTolM);
    CHECK(support_margin_m(body, centre_of_mass_ws(body.skeleton, st.world)) > 0);
    // The knees bend, never backward.
    const EulerAngles knee =
        euler_from_quat(st.pose.local[kRightLeg], joint_limits(kRightLeg).order);
    CHECK(knee[0] > 0);
}

TEST_CASE("a pelvis raised off the legs is lowered onto them", "[generate][body]") {
    const ReachBody body = *make_reach_body(1.8);
    ActiveConfig q = body.standing_config;
    q[kDofHips + 2] = deg_to_rad(20);  // roll lifts one hip joint
    const BodyState st = pose_body(body, q);
    CHECK(st.feet_planted);
    const auto after = foot_contacts_ws(body, st.world);
    const auto before = foot_contacts_ws(body, body.standing_world);
    for (int c = 0; c < 4; ++c) CHECK((after[c] - before[c]).norm() < kFootTolM);
}

TEST_CASE("bad pelvis travel is an error", "[generate][body]") {
    PelvisTravel t;
    t.drop_h = -0.1;
    const auto r = make_reach_body(1.75, t);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("pelvis travel -0.1"));
    CHECK_FALSE(make_reach_body(3.0).ok());
}
