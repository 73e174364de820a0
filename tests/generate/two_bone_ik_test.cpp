#include "core/generate/two_bone_ik.hpp"

#include <catch2/catch.hpp>

using namespace reachdb;

namespace {
constexpr double kLengthTolM = 1e-9;  // exact geometry, double rounding only
}

TEST_CASE("two-bone IK puts the end on a reachable target with bone lengths kept",
          "[generate][ik]") {
    const TwoBoneInput in{Vec3(0, 1, 0), Vec3(0.1, 0.3, 0.05), Vec3(0, 0, 1), 0.45, 0.43};
    const TwoBoneResult r = solve_two_bone(in);
    CHECK(r.reached);
    CHECK((r.end_ws - in.target_ws).norm() < kLengthTolM);
    CHECK((r.mid_ws - in.root_ws).norm() == Approx(0.45).margin(kLengthTolM));
    CHECK((r.end_ws - r.mid_ws).norm() == Approx(0.43).margin(kLengthTolM));
    // The knee bends toward the pole (+Z).
    CHECK(r.mid_ws.z() > 0.5 * (in.root_ws.z() + in.target_ws.z()));
}

TEST_CASE("two-bone IK stretches toward a target out of reach and says so", "[generate][ik]") {
    const TwoBoneInput in{Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), 0.45, 0.43};
    const TwoBoneResult r = solve_two_bone(in);
    CHECK_FALSE(r.reached);
    CHECK(r.end_ws.y() == Approx(1 - 0.88).margin(kLengthTolM));
    CHECK(std::abs(r.mid_ws.z()) < kLengthTolM);  // straight chain
}

TEST_CASE("a fully stretched chain still counts as reached", "[generate][ik]") {
    const TwoBoneInput in{Vec3(0, 0.88, 0), Vec3(0, 0, 0), Vec3(0, 0, 1), 0.45, 0.43};
    CHECK(solve_two_bone(in).reached);
}
