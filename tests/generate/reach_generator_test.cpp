#include "core/generate/reach_generator.hpp"

#include <catch2/catch.hpp>

#include "core/generate/motion_metrics.hpp"
#include "core/generate/reach_sampler.hpp"
#include "core/postures.hpp"

using namespace reachdb;

namespace {
ReachParams forward_reach() {
    ReachParams p;
    p.height_m = 1.75;
    p.velocity_mps = 1.2;
    const Skeleton s = *make_skeleton(p.height_m);
    const WorldPose w = forward_kinematics(s, standing_pose(s));
    p.goal_ws = w.position_ws[kRightArm] + Vec3(-0.1, -0.05, 0.45);
    // Fingers forward (+Z), thumb up, palm facing the midline.
    p.goal_rot = Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY())) *
                 Quat(Eigen::AngleAxisd(-kPi / 2, Vec3::UnitX()));
    return p;
}
}  // namespace

TEST_CASE("a forward reach gives keyframes, frames and metrics within the targets",
          "[generate][reach]") {
    const ReachParams p = forward_reach();
    const GenerateOptions o;
    const auto out = generate_reach(p, o, 1);
    REQUIRE(out.ok());
    REQUIRE(out->accepted());
    const Motion& m = out->motion();
    CHECK(m.keyframes.size() == std::size_t(kKeyframeCount));
    CHECK(m.frames.size() == std::size_t(std::ceil(m.duration_s * o.fps - 1e-9)) + 1);
    const Skeleton s = *make_skeleton(p.height_m);
    CHECK(m.keyframes.front() == pack_pose(standing_pose(s)));
    CHECK(m.frames.front() == m.keyframes.front());
    CHECK(m.frames.back() == m.keyframes.back());
    CHECK(m.metrics.hand_position_error_m < o.position_tolerance_m);
    CHECK(m.metrics.hand_rotation_error_rad < o.rotation_tolerance_rad);
    CHECK(m.metrics.min_clearance_m >= o.clearance_margin_m);
    CHECK(m.metrics.limit_violation_rad < 1e-4);
    CHECK(m.metrics.max_foot_slide_m < 1e-4);
    CHECK(m.metrics.com_margin_m > 0);
    // Nothing in the way: a near-straight palm path with a minimum-jerk bell.
    CHECK(m.metrics.path_straightness < 1.02);
    const ReachBody body = *make_reach_body(p.height_m);
    const auto palm = *palm_trajectory_ws(body.skeleton, m);
    // Fitts's law does not bind here: the requested peak speed is honoured.
    const SpeedProfile sp =
        measure_speed_profile(palm, m.fps, out->timing.lead_s, out->timing.hand_s, p.velocity_mps);
    CHECK(std::abs(sp.peak_error_fraction) < 0.03);
    CHECK(sp.max_deviation_fraction < 0.05);
}

TEST_CASE("unreachable goals are rejected with a reason, not half-solved", "[generate][reach]") {
    ReachParams p = forward_reach();
    p.goal_ws = Vec3(-0.3, 1.2, 1.6);  // 1.6 m in front of a 1.75 m body
    const auto out = generate_reach(p, {}, 1);
    REQUIRE(out.ok());
    REQUIRE_FALSE(out->accepted());
    CHECK(out->rejected().reason == RejectReason::kUnreachable);
    CHECK(reject_reason_name(out->rejected().reason) == "unreachable");
    CHECK_FALSE(out->rejected().detail.empty());
}

TEST_CASE("bad reach parameters and options are clear errors", "[generate][reach]") {
    ReachParams p = forward_reach();
    p.height_m = 3.0;
    auto r = generate_reach(p, {});
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("body height 3 m is out of range"));

    p = forward_reach();
    p.velocity_mps = -1;
    r = generate_reach(p, {});
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("reach velocity -1 m/s is out of range"));

    p = forward_reach();
    p.goal_ws.y() = NAN;
    r = generate_reach(p, {});
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message,
               Catch::Contains("goal position") && Catch::Contains("not finite"));

    GenerateOptions o;
    o.fps = 0;
    r = generate_reach(forward_reach(), o);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("fps 0 is out of range"));
}

TEST_CASE("every frame of sampled reaches keeps the clearance, limits and feet",
          "[generate][reach]") {
    const GenerateOptions o;
    int accepted = 0;
    for (std::uint64_t i = 0; i < 40; ++i) {
        const ReachParams p = sample_reach(5, i);
        const auto out = generate_reach(p, o, i);
        REQUIRE(out.ok());
        if (!out->accepted()) continue;
        ++accepted;
        const MotionMetrics& m = out->motion().metrics;
        CHECK(m.min_clearance_m >= o.clearance_margin_m);
        CHECK(m.limit_violation_rad < 1e-4);
        CHECK(m.max_foot_slide_m < 1e-4);
        CHECK(m.com_margin_m >= 0);
        CHECK(m.hand_position_error_m < o.position_tolerance_m);
    }
    // About 70 % of sampled requests are accepted; most refusals are goal
    // postures a person avoids (RejectReason::kUnnatural).
    CHECK(accepted >= 20);
}

TEST_CASE("near goals use the arm alone; low far goals bend the trunk", "[generate][reach]") {
    auto trunk_bend_rad = [](const Motion& m) {
        const Pose end = *unpack_pose(m.keyframes.back());
        const Quat trunk =
            end.local[kHips] * end.local[kSpine] * end.local[kSpine1] * end.local[kSpine2];
        return rotation_angle_between(trunk, Quat::Identity());
    };
    const auto near = generate_reach(forward_reach(), {}, 1);
    REQUIRE(near.ok());
    REQUIRE(near->accepted());
    CHECK(near->trunk_use < 0.05);
    // A few degrees: see IkOptions::min_trunk_use.
    CHECK(trunk_bend_rad(near->motion()) < deg_to_rad(5));

    ReachParams low = forward_reach();
    low.goal_ws = Vec3(-0.25, 0.55, 0.45);  // below the knees' height plus a bit, well in front
    low.goal_rot = Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitX())) *
                   Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()));
    const auto far = generate_reach(low, {}, 1);
    REQUIRE(far.ok());
    if (!far->accepted()) FAIL(far->rejected().detail);
    CHECK(far->trunk_use == Approx(1.0));
    CHECK(trunk_bend_rad(far->motion()) > deg_to_rad(15));
}

TEST_CASE("where the body blocks the straight line, the palm goes around on a gentle curve",
          "[generate][reach][detour]") {
    // Sampled reaches (seed 1) whose straight palm line collides with the body.
    int detours = 0, accepted = 0;
    for (std::uint64_t i : {16u, 139u, 183u, 263u, 474u, 490u}) {
        const ReachParams p = sample_reach(1, i);
        const GenerateOptions o;
        const auto out = generate_reach(p, o, i);
        REQUIRE(out.ok());
        if (!out->accepted()) continue;
        ++accepted;
        CHECK(out->path_kind != PathKind::kStraight);
        detours += out->path_kind == PathKind::kDetour;
        const MotionMetrics& m = out->motion().metrics;
        CHECK(m.min_clearance_m >= o.clearance_margin_m);
        CHECK(m.limit_violation_rad < 1e-4);
        CHECK(m.max_foot_slide_m < 1e-4);
        // Deterministic: the same bytes again.
        const auto again = generate_reach(p, o, i);
        REQUIRE(again.ok());
        REQUIRE(again->accepted());
        CHECK(again->motion().frames == out->motion().frames);
        // Never more curved than the joint-space planner alone.
        GenerateOptions rrt_only = o;
        rrt_only.planner.detour_steps = 0;
        const auto planned = generate_reach(p, rrt_only, i);
        REQUIRE(planned.ok());
        if (!planned->accepted()) continue;
        CHECK(planned->path_kind == PathKind::kPlanned);
        INFO("index " << i << ": " << m.path_straightness << ", RRT alone "
                      << planned->motion().metrics.path_straightness);
        constexpr double kStraightnessSlack = 0.01;  // densified path vs float frames
        CHECK(m.path_straightness <=
              planned->motion().metrics.path_straightness + kStraightnessSlack);
        CHECK(m.path_straightness < 1.35);
    }
    CHECK(accepted >= 5);
    CHECK(detours >= 3);
}
