#include "core/generate/min_jerk.hpp"

#include <catch2/catch.hpp>

using namespace reachdb;

TEST_CASE("minimum-jerk profile starts, ends and peaks as Flash and Hogan give it",
          "[generate][timing]") {
    CHECK(min_jerk_fraction(0) == 0);
    CHECK(min_jerk_fraction(1) == Approx(1));
    CHECK(min_jerk_fraction(0.5) == Approx(0.5));
    CHECK(min_jerk_fraction(-1) == 0);
    CHECK(min_jerk_fraction(2) == Approx(1));
    CHECK(min_jerk_rate(0.5) == Approx(kMinJerkPeakOverMean));
    CHECK(min_jerk_rate(0) == 0);
    CHECK(min_jerk_rate(1) == 0);
    // Peak speed L / T * 1.875 equals the requested speed.
    const double t = min_jerk_duration_s(0.6, 1.5);
    CHECK(0.6 / t * kMinJerkPeakOverMean == Approx(1.5));
}
