#include "core/generate/whole_body_ik.hpp"

#include <catch2/catch.hpp>
#include <random>

#include "core/generate/reach_planner.hpp"
#include "core/joint_limits.hpp"

using namespace reachdb;

namespace {
// Euler round trips of clamped angles: well below a thousandth of a degree.
constexpr double kLimitTolRad = 1e-6;

// A configuration drawn from the middle of every DOF's range.
ActiveConfig random_config(const ReachBody& body, std::mt19937_64& rng, double spread) {
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    ActiveConfig q;
    for (int k = 0; k < kActiveDofs; ++k) {
        const double mid = 0.5 * (body.lower[k] + body.upper[k]);
        q[k] = mid + spread * u(rng) * (body.upper[k] - body.lower[k]);
    }
    q.head<3>() *= 0.3;  // little pelvis travel
    return clamp_to_bounds(body, q);
}
}  // namespace

TEST_CASE("whole-body IK reaches goals made by reachable postures, within the limits",
          "[generate][ik]") {
    const ReachBody body = *make_reach_body(1.75);
    const IkOptions options;
    std::mt19937_64 rng(7);
    int tried = 0, reached = 0;
    while (tried < 30) {
        const ActiveConfig truth = random_config(body, rng, 0.6);
        if (!check_state(body, truth, {}).valid) continue;
        ++tried;
        const WorldPose w = pose_body(body, truth).world;
        const IkTarget target{palm_position_ws(body.skeleton, w), palm_rotation_ws(w), 1.0};
        const IkResult r = solve_whole_body_ik(body, target, body.standing_config,
                                               body.standing_config, options, 400);
        reached += r.converged;
        // Converged or not, the answer never leaves the joint ranges.
        CHECK((r.config.array() >= body.lower.array()).all());
        CHECK((r.config.array() <= body.upper.array()).all());
        const BodyState st = pose_body(body, r.config);
        CHECK(limit_violation(st.pose).angle_rad < kLimitTolRad);
        if (r.converged) {
            const HandError e = hand_error(body, st.world, target);
            CHECK(e.position_m.norm() <= options.position_tolerance_m);
            CHECK(e.rotation_rad.norm() <= options.rotation_tolerance_rad);
        }
    }
    // Some postures are found only from another start (a redundant arm);
    // most are reached from standing.
    CHECK(reached >= 24);
}

TEST_CASE("whole-body IK does not claim a goal beyond reach", "[generate][ik]") {
    const ReachBody body = *make_reach_body(1.6);
    const IkTarget target{Vec3(-0.2, 1.2, 1.5), Quat::Identity(), 1.0};
    const IkResult r =
        solve_whole_body_ik(body, target, body.standing_config, body.standing_config, {}, 200);
    CHECK_FALSE(r.converged);
    CHECK(r.position_error_m > 0.3);
    const BodyState st = pose_body(body, r.config);
    CHECK(limit_violation(st.pose).angle_rad < kLimitTolRad);
}

TEST_CASE("bad IK options are errors naming the value", "[generate][ik]") {
    IkOptions o;
    o.max_iterations = 0;
    REQUIRE_FALSE(o.validate().ok());
    CHECK_THAT(o.validate().error().message, Catch::Contains("max_iterations 0"));
    o = {};
    o.position_tolerance_m = -1;
    CHECK_FALSE(o.validate().ok());
}
