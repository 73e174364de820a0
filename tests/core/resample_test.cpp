#include "core/resample.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/skeleton.hpp"

using namespace reachdb;

namespace {
// Doubles throughout: lerp and slerp of these values are exact to ~1e-15.
constexpr double kEps = 1e-12;

// Root moving 1 m per frame along x, the right forearm turning 0.1 rad per frame about y.
std::vector<Pose> ramp(int frames) {
    std::vector<Pose> poses(static_cast<std::size_t>(frames));
    for (int f = 0; f < frames; ++f) {
        poses[std::size_t(f)].root_ws = Vec3(f, 1.0, 0.0);
        poses[std::size_t(f)].local[kRightForeArm] =
            Quat(Eigen::AngleAxisd(0.1 * f, Vec3::UnitY()));
    }
    return poses;
}
}  // namespace

TEST_CASE("resampling keeps the span and interpolates roots and rotations", "[core][resample]") {
    const std::vector<Pose> in = ramp(31);  // 1 s at 30 fps
    SECTION("30 -> 60 fps: twice the frames, halfway values between") {
        const std::vector<Pose> out = resample_poses(in, 30, 60);
        REQUIRE(out.size() == 61);
        CHECK(out[1].root_ws.x() == Approx(0.5).margin(kEps));
        CHECK(out[60].root_ws.x() == Approx(30).margin(kEps));
        const double angle = Eigen::AngleAxisd(out[3].local[kRightForeArm]).angle();
        CHECK(angle == Approx(0.15).margin(kEps));
    }
    SECTION("30 -> 24 fps: the last frame at the nearest whole frame") {
        const std::vector<Pose> out = resample_poses(in, 30, 24);
        REQUIRE(out.size() == 25);
        CHECK(out[24].root_ws.x() == Approx(30).margin(kEps));
        CHECK(out[1].root_ws.x() == Approx(1.25).margin(kEps));
    }
    SECTION("the same rate or a single pose returns the input") {
        CHECK(resample_poses(in, 30, 30).size() == in.size());
        CHECK(resample_poses(std::span(in).first(1), 30, 60).size() == 1);
    }
    SECTION("rotations stay unit with w >= 0") {
        for (const Pose& p : resample_poses(in, 30, 50))
            for (const Quat& q : p.local) {
                CHECK(q.norm() == Approx(1).margin(kEps));
                CHECK(q.w() >= 0);
            }
    }
}

TEST_CASE("resampling to a frame count stretches the clip onto it", "[core][resample]") {
    const std::vector<Pose> in = ramp(31);
    SECTION("31 -> 16 frames: every other source frame, the ends kept") {
        const std::vector<Pose> out = resample_to_count(in, 16);
        REQUIRE(out.size() == 16);
        CHECK(out[0].root_ws.x() == Approx(0).margin(kEps));
        CHECK(out[1].root_ws.x() == Approx(2).margin(kEps));
        CHECK(out[15].root_ws.x() == Approx(30).margin(kEps));
    }
    SECTION("31 -> 41 frames: in between values interpolated") {
        const std::vector<Pose> out = resample_to_count(in, 41);
        REQUIRE(out.size() == 41);
        CHECK(out[1].root_ws.x() == Approx(0.75).margin(kEps));
        CHECK(out[40].root_ws.x() == Approx(30).margin(kEps));
        const double angle = Eigen::AngleAxisd(out[2].local[kRightForeArm]).angle();
        CHECK(angle == Approx(0.15).margin(kEps));
    }
}
