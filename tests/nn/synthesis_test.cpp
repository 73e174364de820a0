#include "core/nn/synthesis.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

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

namespace {
// A plan whose phases fall between the frames of a 1 s clip at 30 fps.
ReachTiming test_timing() {
    ReachTiming t;
    t.lead_s = 0.15, t.hand_s = 0.7, t.settle_s = 0.15;
    return t;
}

// Frames of a motion at 30 fps spanning test_timing() (the keyframes resampled).
std::vector<PoseVector> test_frames(std::uint64_t seed) {
    Rng rng(seed);
    const Motion m = test::synthetic_motion(test::random_reach(rng));
    std::vector<Pose> keys;
    for (const PoseVector& k : m.keyframes) keys.push_back(*unpack_pose(k));
    std::vector<PoseVector> frames;
    for (int f = 0; f <= 30; ++f) {
        const double u = f / 30.0 * (kKeyframeCount - 1);
        const int k = std::min(int(u), kKeyframeCount - 2);
        const double a = u - k;
        Pose p = keys[std::size_t(k)];
        p.root_ws += a * (keys[std::size_t(k) + 1].root_ws - p.root_ws);
        for (int j = 0; j < kJointCount; ++j)
            p.local[j] = p.local[j].slerp(a, keys[std::size_t(k) + 1].local[j]).normalized();
        frames.push_back(pack_pose(p));
    }
    return frames;
}
}  // namespace

TEST_CASE("an end correction is blended in without a jump", "[nn][synthesis]") {
    std::vector<PoseVector> frames = test_frames(2);
    Pose end = *unpack_pose(frames.back());
    end.root_ws += Vec3(0.02, -0.01, 0.03);
    end.local[kRightForeArm] = axis_rotation(1, 0.2) * end.local[kRightForeArm];
    const PoseVector corrected = pack_pose(end);
    const std::vector<PoseVector> original = frames;
    const ReachTiming t = test_timing();
    blend_end_correction(frames, corrected, 30, t);
    CHECK(frames.front() == original.front());
    CHECK(frames.back() == corrected);
    // Nothing while the gaze leads, the minimum-jerk share of the root
    // correction over the hand's travel, all of it from the arrival on.
    for (std::size_t f = 0; f + 1 < frames.size(); ++f) {
        const double w = eased(f / 30.0, t.lead_s, t.lead_s + t.hand_s);
        CHECK(frames[f][2] - original[f][2] == Approx(0.03 * w).margin(1e-6));
        if (f / 30.0 <= t.lead_s) CHECK(frames[f] == original[f]);
    }
}

TEST_CASE("a synthesized clip holds still at both ends as the ground truth does",
          "[nn][synthesis]") {
    std::vector<PoseVector> frames = test_frames(3);
    const std::vector<PoseVector> original = frames;
    const ReachTiming t = test_timing();
    anchor_ends(frames, 30, t);
    const double arrive_s = t.lead_s + t.hand_s;
    double largest_step = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const double time_s = f / 30.0;
        if (time_s <= t.lead_s) {
            // The body waits for the gaze: only the neck and head move.
            for (int j = 0; j < kJointCount; ++j) {
                const int q = joint_quat_index(j);
                const bool head = j == kNeck || j == kHead;
                for (int c = q; c < q + 4; ++c)
                    CHECK(frames[f][std::size_t(c)] ==
                          Approx(head ? original[f][std::size_t(c)] : frames[0][std::size_t(c)])
                              .margin(1e-6));
            }
            CHECK(frames[f][1] == Approx(frames[0][1]).margin(1e-6));
        }
        if (time_s >= arrive_s) CHECK(frames[f] == frames.back());  // at rest on the goal
        if (f > 0)
            for (std::size_t c = 0; c < 3; ++c)
                largest_step =
                    std::max(largest_step, double(std::abs(frames[f][c] - frames[f - 1][c])));
    }
    CHECK(frames.front() == original.front());
    CHECK(frames.back() == original.back());
    // Between the holds the keyframes still drive the clip.
    CHECK(frames[15] == original[15]);
    // No pop: the root never steps further than the unanchored clip's largest step allows.
    double original_step = 0;
    for (std::size_t f = 1; f < original.size(); ++f)
        for (std::size_t c = 0; c < 3; ++c)
            original_step =
                std::max(original_step, double(std::abs(original[f][c] - original[f - 1][c])));
    CHECK(largest_step <= 2.5 * original_step + 1e-6);
}

TEST_CASE("synthesis parameters are validated", "[nn][synthesis]") {
    SynthesisParams p;
    CHECK(p.validate().ok());
    p.fps = 0;
    CHECK(p.validate().error().message == "frame rate 0 fps: valid is 0 < fps <= 1000");
}
