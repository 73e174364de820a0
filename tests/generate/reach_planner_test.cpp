#include "core/generate/reach_planner.hpp"

#include <catch2/catch.hpp>

using namespace reachdb;

namespace {
constexpr double kDenseStep = 0.005;  // config units: finer than the planner's own checks

// The right arm forward and bent across in front of the chest, a posture the
// direct joint-space line from standing may not reach without help.
ActiveConfig across_chest(const ReachBody& body) {
    ActiveConfig q = body.standing_config;
    q[kDofShoulder + 0] = deg_to_rad(80);
    q[kDofShoulder + 1] = deg_to_rad(10);
    q[kDofElbow + 0] = deg_to_rad(110);
    return q;
}
}  // namespace

TEST_CASE("RRT-Connect paths keep the clearance in every state", "[generate][planner]") {
    const ReachBody body = *make_reach_body(1.75);
    const StateConstraints c;
    const ActiveConfig goal = across_chest(body);
    REQUIRE(check_state(body, goal, c).valid);
    const auto path = plan_joint_path(body, body.standing_config, goal, PlannerOptions{}, c, 42);
    REQUIRE(path.size() >= 2);
    CHECK((path.front() - body.standing_config).norm() < 1e-12);
    CHECK((path.back() - goal).norm() < 1e-12);
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        const int steps = std::max(1, int(std::ceil((path[i + 1] - path[i]).norm() / kDenseStep)));
        for (int s = 0; s <= steps; ++s) {
            const StateCheck st =
                check_state(body, path[i] + (path[i + 1] - path[i]) * (double(s) / steps), c);
            // The planner checks at its own resolution; between its checks a
            // state may dip by at most a millimetre below the margin.
            constexpr double kBetweenChecksM = 0.001;
            CHECK(st.clearance_m >= c.clearance_margin_m - kBetweenChecksM);
            CHECK(st.feet_planted);
        }
    }
}

TEST_CASE("the planner gives the same path for the same seed", "[generate][planner]") {
    const ReachBody body = *make_reach_body(1.75);
    const ActiveConfig goal = across_chest(body);
    const auto a = plan_joint_path(body, body.standing_config, goal, PlannerOptions{}, {}, 9);
    const auto b = plan_joint_path(body, body.standing_config, goal, PlannerOptions{}, {}, 9);
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i] == b[i]);
}

TEST_CASE("a straight palm line away from the body is tracked collision-free",
          "[generate][planner]") {
    const ReachBody body = *make_reach_body(1.75);
    const Vec3 shoulder = body.standing_world.position_ws[kRightArm];
    const IkTarget goal{shoulder + Vec3(-0.15, -0.1, 0.45),
                        Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY())), 0.0};
    const StraightTrack t =
        track_straight_line(body, body.standing_config, goal, body.standing_config, {}, {}, {});
    CHECK(t.goal.converged);
    CHECK(t.on_line);
    CHECK(t.all_valid);
}
