#include "core/generate/reach_sampler.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace reachdb;

TEST_CASE("sampled reaches follow the paper's ranges", "[generate][sampler]") {
    const SamplingOptions o;
    for (std::uint64_t i = 0; i < 300; ++i) {
        const ReachParams p = sample_reach(3, i, o);
        REQUIRE(p.validate().ok());
        const double steps = (p.height_m - 1.5) / 0.1;
        CHECK(std::abs(steps - std::round(steps)) < 1e-9);
        CHECK(p.height_m >= 1.5 - 1e-12);
        CHECK(p.height_m <= 2.0 + 1e-12);
        CHECK(p.velocity_mps >= 0.8);
        CHECK(p.velocity_mps <= 2.0);
        CHECK(p.goal_ws.y() >= o.min_goal_y_h * p.height_m);
        CHECK(p.goal_ws.y() <= o.max_goal_y_h * p.height_m);
        CHECK(p.goal_ws.x() <= o.max_left_x_h * p.height_m);
    }
}

TEST_CASE("sampling depends only on seed and index", "[generate][sampler]") {
    const ReachParams a = sample_reach(11, 1234);
    const ReachParams b = sample_reach(11, 1234);
    CHECK(a.height_m == b.height_m);
    CHECK(a.velocity_mps == b.velocity_mps);
    CHECK(a.goal_ws == b.goal_ws);
    CHECK(a.goal_rot.coeffs() == b.goal_rot.coeffs());
    CHECK(sample_reach(12, 1234).goal_ws != a.goal_ws);
    CHECK(sample_reach(11, 1235).goal_ws != a.goal_ws);
}

TEST_CASE("the validation split holds about a tenth, fixed by seed and index",
          "[generate][sampler]") {
    int held_out = 0;
    for (std::uint64_t i = 0; i < 10000; ++i) held_out += is_validation(4, i);
    CHECK(held_out > 900);  // binomial(10000, 0.1): sd 30
    CHECK(held_out < 1100);
    CHECK(is_validation(4, 77) == is_validation(4, 77));
}

TEST_CASE("bad sampling options are errors naming the value", "[generate][sampler]") {
    SamplingOptions o;
    o.max_velocity_mps = -1;
    REQUIRE_FALSE(o.validate().ok());
    CHECK_THAT(o.validate().error().message, Catch::Contains("velocity range 0.8 to -1 m/s"));
    o = {};
    o.max_height_m = 3.0;
    CHECK_THAT(o.validate().error().message, Catch::Contains("height range 1.5 to 3 m"));
}
