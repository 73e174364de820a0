#include "core/nn/synthesis.hpp"

#include <catch2/catch.hpp>

#include "core/generate/reach_generator.hpp"
#include "tests/nn/synthetic_motions.hpp"

using namespace reachdb;
using namespace reachdb::nn;

TEST_CASE("the ground truth's timing rule sets the duration", "[nn][synthesis]") {
    const GenerateOptions g;
    const double lead_settle = g.body_language.gaze_lead_s + g.timing.settle_s;
    // A long reach: minimum jerk at the requested peak speed.
    CHECK(clip_duration_s(0.8, 1.5) == Approx(lead_settle + 1.875 * 0.8 / 1.5));
    // A short fast one: Fitts's law, not a flick.
    CHECK(clip_duration_s(0.1, 2.0) == Approx(lead_settle + fitts_duration_s(0.1, g.timing)));
    CHECK(clip_duration_s(0.0, 1.5) > lead_settle);
    CHECK(min_jerk_weight(0) == 0);
    CHECK(min_jerk_weight(0.5) == Approx(0.5));
    CHECK(min_jerk_weight(1) == 1);
}

TEST_CASE("an end correction is blended in without a jump", "[nn][synthesis]") {
    Rng rng(2);
    const Motion m = test::synthetic_motion(test::random_reach(rng));
    std::vector<PoseVector> frames(m.keyframes.begin(), m.keyframes.end());
    Pose end = *unpack_pose(frames.back());
    end.root_ws += Vec3(0.02, -0.01, 0.03);
    end.local[kRightForeArm] = axis_rotation(1, 0.2) * end.local[kRightForeArm];
    const PoseVector corrected = pack_pose(end);
    const std::vector<PoseVector> original = frames;
    blend_end_correction(frames, corrected);
    CHECK(frames.front() == original.front());
    CHECK(frames.back() == corrected);
    // Each frame moves by the minimum-jerk share of the root correction.
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const double w = min_jerk_weight(double(f) / (frames.size() - 1));
        CHECK(frames[f][2] - original[f][2] == Approx(0.03 * w).margin(1e-6));
    }
}

TEST_CASE("synthesis parameters are validated", "[nn][synthesis]") {
    SynthesisParams p;
    CHECK(p.validate().ok());
    p.fps = 0;
    CHECK(p.validate().error().message == "frame rate 0 fps: valid is 0 < fps <= 1000");
}
