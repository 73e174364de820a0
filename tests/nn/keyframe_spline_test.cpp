#include "core/nn/keyframe_spline.hpp"

#include <catch2/catch.hpp>

#include "tests/nn/synthetic_motions.hpp"

using namespace reachdb;
using namespace reachdb::nn;

namespace {
// Keyframes are float32 and the spline double: passing through a keyframe
// is exact up to the float rounding of the stored pose (~1e-7) and the QR solve.
constexpr float kThroughKeyframe = 1e-5f;

float max_difference(const PoseVector& a, const PoseVector& b) {
    float d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
    return d;
}
}  // namespace

TEST_CASE("the keyframe spline passes through the 11 keyframes", "[nn][spline]") {
    Rng rng(4);
    const Motion m = test::synthetic_motion(test::random_request(rng));
    const KeyframeSpline s = *fit_keyframe_spline(m.keyframes);
    for (int k = 0; k < kKeyframeCount; ++k)
        CHECK(max_difference(evaluate_pose(s, k / 10.0), m.keyframes[std::size_t(k)]) < kThroughKeyframe);
    const std::vector<PoseVector> frames = sample_frames(s, 31);
    REQUIRE(frames.size() == 31);
    CHECK(max_difference(frames.front(), m.keyframes.front()) < kThroughKeyframe);
    CHECK(max_difference(frames.back(), m.keyframes.back()) < kThroughKeyframe);
    for (const PoseVector& f : frames) CHECK(unpack_pose(f).ok());  // unit quaternions, w >= 0
}

TEST_CASE("quaternion signs of the keyframes do not change the motion", "[nn][spline]") {
    Rng rng(5);
    const Motion m = test::synthetic_motion(test::random_request(rng));
    std::vector<PoseVector> flipped = m.keyframes;
    for (int k = 3; k < kKeyframeCount; k += 2)
        for (int c = 0; c < 4; ++c) flipped[std::size_t(k)][std::size_t(joint_quat_index(kRightArm) + c)] *= -1;
    const KeyframeSpline a = *fit_keyframe_spline(m.keyframes), b = *fit_keyframe_spline(flipped);
    for (int f = 0; f <= 20; ++f)
        CHECK(max_difference(evaluate_pose(a, f / 20.0), evaluate_pose(b, f / 20.0)) < kThroughKeyframe);
}

TEST_CASE("the spline refuses the wrong keyframe count", "[nn][spline]") {
    std::vector<PoseVector> ten(10);
    CHECK(fit_keyframe_spline(ten).error().message == "spline needs 11 keyframes, got 10");
}
