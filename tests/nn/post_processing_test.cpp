// The synthesis post-processing keeps every frame inside the joint ranges,
// pushes self-collisions apart and does so without pops (docs/network.md,
// "Post-processing: limits and self-collision").
#include <catch2/catch.hpp>

#include "core/body_capsules.hpp"
#include "core/forward_kinematics.hpp"
#include "core/generate/naturalness.hpp"
#include "core/generate/reach_generator.hpp"
#include "core/generate/reach_sampler.hpp"
#include "core/joint_limits.hpp"
#include "core/limit_projection.hpp"
#include "core/nn/chain_trainer.hpp"
#include "core/nn/ik_correction.hpp"
#include "core/nn/synthesis.hpp"
#include "core/postures.hpp"
#include "tests/nn/quick_chain.hpp"
#include "tests/nn/synthetic_motions.hpp"

using namespace reachdb;
using namespace reachdb::nn;

namespace {
// reachdb eval counts a joint beyond its range by more than 0.1 degree as a
// violation; the projection leaves float rounding of the pose vector (~1e-6 rad).
constexpr double kLimitToleranceRad = 1.745e-3;
// The generator's self-collision margin (GenerateOptions::clearance_margin_m).
constexpr double kMarginM = 0.005;
// The IK stops within 0.2 mm; 5 mm leaves room for one that stops at its limit.
constexpr double kHandOnGoalM = 0.005;
// Legs re-solved by two-bone IK onto the planted ankles (float rounding).
constexpr double kFeetPlantedM = 1e-4;

// Pops, on the joint origins of the pelvis, trunk, head and arms and the palm
// in world space. Not the legs: with the knee near straight, the planted
// leg's knee swings forward by centimetres for a pelvis that drops by a
// millimetre, in the network's motion as in the generator's (docs/network.md).
struct Steps {
    double step_m = 0;  // largest frame-to-frame displacement of a point
    double kink_m = 0;  // largest change of that displacement between successive frames
};

Steps steps_of(const Skeleton& sk, const std::vector<PoseVector>& frames) {
    Steps s;
    constexpr int kPoints = kLeftUpLeg + 1;  // the joints above the legs and the palm
    std::array<Vec3, kPoints> prev{}, prev_step{};
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const WorldPose w = forward_kinematics(sk, *unpack_pose(frames[f]));
        for (int i = 0; i < kPoints; ++i) {
            const Vec3 p = i < kLeftUpLeg ? w.position_ws[i] : palm_position_ws(sk, w);
            if (f > 0) {
                const Vec3 step = p - prev[i];
                s.step_m = std::max(s.step_m, step.norm());
                if (f > 1) s.kink_m = std::max(s.kink_m, (step - prev_step[i]).norm());
                prev_step[i] = step;
            }
            prev[i] = p;
        }
    }
    return s;
}

double min_clearance_m(const Skeleton& sk, const std::vector<PoseVector>& frames) {
    const BodyCapsules capsules = make_body_capsules(sk);
    double best = INFINITY;
    for (const PoseVector& v : frames)
        best = std::min(
            best, min_clearance(capsules, forward_kinematics(sk, *unpack_pose(v))).distance_m);
    return best;
}

double max_limit_violation_rad(const std::vector<PoseVector>& frames) {
    double worst = 0;
    for (const PoseVector& v : frames)
        worst = std::max(worst, limit_violation(*unpack_pose(v)).angle_rad);
    return worst;
}

Quat random_rotation(Rng& rng) {
    Quat q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    return q.normalized();
}
}  // namespace

TEST_CASE("the limit projection lands in range, nearer than clamping", "[nn][limits]") {
    Rng rng(7);
    for (int trial = 0; trial < 2000; ++trial) {
        const int joint = int(rng.below(kJointCount));
        const Quat q = random_rotation(rng);
        const Quat p = nearest_in_range(joint, q);
        INFO("joint " << kJointNames[joint] << " trial " << trial);
        CHECK(limit_violation_rad(joint, p) < kLimitToleranceRad);
        // Clamping each Euler angle is in range too, but never nearer.
        constexpr double kRoundingRad = 1e-9;
        CHECK(p.angularDistance(q) <= clamp_to_limits(joint, q).angularDistance(q) + kRoundingRad);
    }
    // Inside the range nothing moves, bit for bit.
    const Skeleton sk = *make_skeleton(1.75);
    Pose standing = standing_pose(sk);
    const Pose before = standing;
    CHECK_FALSE(project_to_limits(standing));
    for (int j = 0; j < kJointCount; ++j)
        CHECK(standing.local[j].coeffs() == before.local[j].coeffs());
}

TEST_CASE("the limit projection is exact for joints with one or two free angles", "[nn][limits]") {
    // Their closed form against a search over the whole range: a grid of
    // each free angle, then a finer grid around its best cell.
    constexpr int kCells = 60;
    constexpr int kRefinements = 3;
    // The refined search lands within ~(range / 60^4) of the true optimum.
    constexpr double kSearchRad = 1e-5;
    const int joints[] = {kRightShoulder, kRightForeArm, kRightHand, kRightLeg,
                          kRightToeBase,  kLeftForeArm,  kLeftHand,  kLeftLeg};
    Rng rng(11);
    for (const int joint : joints) {
        const JointLimits& l = joint_limits(joint);
        const int free = l.max_rad[1] > l.min_rad[1] ? 2 : 1;
        for (int trial = 0; trial < 40; ++trial) {
            const Quat q = random_rotation(rng);
            EulerAngles lo = l.min_rad, hi = l.max_rad, best = l.min_rad;
            double best_rad = INFINITY;
            for (int level = 0; level <= kRefinements; ++level) {
                const EulerAngles cell = (hi - lo) / kCells;
                EulerAngles a = l.min_rad;
                for (int i = 0; i <= kCells; ++i)
                    for (int k = 0; k <= (free == 2 ? kCells : 0); ++k) {
                        a[0] = lo[0] + i * cell[0];
                        if (free == 2) a[1] = lo[1] + k * cell[1];
                        const double d = quat_from_euler(a, l.order).angularDistance(q);
                        if (d < best_rad) best_rad = d, best = a;
                    }
                lo = (best - cell).cwiseMax(l.min_rad);
                hi = (best + cell).cwiseMin(l.max_rad);
            }
            const Quat p = nearest_in_range(joint, q);
            INFO("joint " << kJointNames[joint] << " trial " << trial);
            CHECK(limit_violation_rad(joint, p) < kLimitToleranceRad);
            CHECK(p.angularDistance(q) <= best_rad + kSearchRad);
        }
    }
}

TEST_CASE("the limit projection is continuous near the shoulder's gimbal lock", "[nn][limits]") {
    // The hanging right arm (about +80 degrees about Z) turned about its own
    // axis beyond the range's -90 degrees and swung: a smooth path whose
    // Euler decomposition swings near the lock. Past t = 0.85 the path
    // crosses the lock while out of range and the nearest in-range rotation
    // moves to the other side: a jump of some 5 degrees no projection onto
    // this non-convex range avoids (docs/network.md).
    constexpr int kSteps = 170;
    constexpr double kStepRad = 0.005;
    // Projected steps may lengthen where the path slides along the range's
    // boundary, but a jump would be many input steps at once.
    constexpr double kMaxStepGrowth = 4;
    Quat previous = Quat::Identity();
    for (int s = 0; s <= kSteps; ++s) {
        const double t = s * kStepRad;
        const Quat q = axis_rotation(2, deg_to_rad(85) + 0.2 * t) * axis_rotation(0, -1.7 + t) *
                       axis_rotation(1, 0.3 * std::sin(3 * t));
        const Quat p = nearest_in_range(kRightArm, q);
        CHECK(limit_violation_rad(kRightArm, p) < kLimitToleranceRad);
        if (s > 0) CHECK(p.angularDistance(previous) < kMaxStepGrowth * 2 * kStepRad);
        previous = p;
    }
}

TEST_CASE("colliding frames are pushed apart without a pop", "[nn][collision]") {
    ReachParams params;
    params.height_m = 1.75;
    params.velocity_mps = 1.0;
    const Skeleton sk = *make_skeleton(params.height_m);
    const Pose start = standing_pose(sk);
    // A motion of 31 frames (1 s at 30 fps) in which the hanging left arm
    // swings into the hip and the right arm is pressed across the front of
    // the body, both peaking mid-motion and easing back.
    constexpr int kFrames = 31;
    constexpr double kFps = 30;
    std::vector<PoseVector> frames;
    for (int f = 0; f < kFrames; ++f) {
        const double bump = std::sin(kPi * f / (kFrames - 1));
        Pose p = start;
        p.local[kLeftArm] = axis_rotation(2, -0.2 * bump) * start.local[kLeftArm];
        p.local[kRightArm] =
            axis_rotation(1, 0.15 * bump) * axis_rotation(2, 0.15 * bump) * start.local[kRightArm];
        frames.push_back(pack_pose(p));
    }
    const WorldPose end_w = forward_kinematics(sk, *unpack_pose(frames.back()));
    params.goal_ws = palm_position_ws(sk, end_w);
    params.goal_rot = palm_rotation_ws(end_w);
    REQUIRE(min_clearance_m(sk, frames) < -0.01);  // the set-up really collides

    auto corrector = make_ik_corrector()(sk, params);
    REQUIRE(corrector.ok());
    std::vector<PoseVector> pushed = frames;
    ReachTiming no_settle;  // the hand travels to the last frame
    no_settle.hand_s = double(frames.size() - 1) / kFps;
    REQUIRE((*corrector)->push_apart(pushed, kFps, no_settle).ok());
    INFO("clearance " << min_clearance_m(sk, frames) << " -> " << min_clearance_m(sk, pushed));
    CHECK(min_clearance_m(sk, pushed) >= kMarginM);
    CHECK(pushed.front() == frames.front());  // the start pose stays
    CHECK(max_limit_violation_rad(pushed) < kLimitToleranceRad);
    const WorldPose last = forward_kinematics(sk, *unpack_pose(pushed.back()));
    CHECK((palm_position_ws(sk, last) - params.goal_ws).norm() < kHandOnGoalM);
    // No pop: the push follows the penetration, which starts at contact and
    // grows by 4 mm a frame here; it is faded in over 0.15 s. Measured: the
    // largest step 12 -> 32 mm, its largest change 1.3 -> 28.5 mm, against
    // some 60 mm a pop of the 47 mm push in one frame would make.
    const Steps a = steps_of(sk, frames), b = steps_of(sk, pushed);
    INFO("step " << a.step_m << " -> " << b.step_m << " m, kink " << a.kink_m << " -> " << b.kink_m
                 << " m");
    constexpr double kPopM = 0.035;
    CHECK(b.step_m <= a.step_m + kPopM);
    CHECK(b.kink_m <= a.kink_m + kPopM);
}

TEST_CASE("the end correction reaches the goal from end poses in another basin",
          "[nn][post_processing]") {
    // Goals the generator reached; the correction seeded with end poses drawn
    // anywhere in the body's bounds, as a poor network may end (an arm behind
    // the back for a goal in front). Seeded there, the IK stalls for some; the
    // fresh solve from standing then takes over.
    constexpr int kGoals = 6;
    constexpr int kSeedsPerGoal = 8;
    Rng rng(5);
    int goals = 0, tries = 0, reached = 0;
    for (std::uint64_t i = 0; goals < kGoals; ++i) {
        const ReachParams p = sample_reach(3, i);
        const auto gt = generate_reach(p, GenerateOptions{}, i);
        if (!gt.ok() || !gt->accepted()) continue;
        ++goals;
        const ReachBody body = *make_reach_body(p.height_m);
        auto corrector = make_ik_corrector()(body.skeleton, p);
        REQUIRE(corrector.ok());
        for (int k = 0; k < kSeedsPerGoal; ++k) {
            ActiveConfig q;
            for (int d = 0; d < kActiveDofs; ++d)
                q[d] = body.lower[d] + rng.uniform() * (body.upper[d] - body.lower[d]);
            const auto end = (*corrector)->correct_end(pose_body(body, q).pose);
            REQUIRE(end.ok());
            // As synthesis uses it: the last frame of a motion, its legs planted.
            constexpr double kFps = 30;
            std::vector<PoseVector> frames(std::size_t(kFps), pack_pose(body.standing));  // 1 s
            frames.back() = pack_pose(*end);
            REQUIRE((*corrector)->plant_feet(frames, kFps).ok());
            const Vec3 palm_ws = palm_position_ws(
                body.skeleton, forward_kinematics(body.skeleton, *unpack_pose(frames.back())));
            INFO("goal " << i << " seed " << k << ": " << (palm_ws - p.goal_ws).norm() << " m off");
            ++tries;
            reached += (palm_ws - p.goal_ws).norm() < kHandOnGoalM;
        }
    }
    CHECK(reached == tries);
}

TEST_CASE("planted knees follow a sinking pelvis without a pop", "[nn][post_processing]") {
    // The pelvis holds 2 mm above standing height (raw legs over-stretched)
    // for half a second, then sinks 1.5 mm a frame through full leg
    // extension. Hard two-bone legs stay straight until it passes standing
    // height, then the knee bends as the square root of the drop: its
    // frame-to-frame step jumps by 1.5 cm in one frame. Softened, the knees
    // unlock over the soft zone's fade-in and then follow smoothly.
    constexpr int kFrames = 40;
    constexpr int kHoldFrames = 15;
    constexpr double kFps = 30;
    constexpr double kHoldAboveM = 0.002;
    constexpr double kSinkPerFrameM = 0.0015;
    // Measured: 20.7 mm hard (at the passage); soft 7.1 mm, at the start,
    // where the fading-in zone first reaches the over-stretched legs, 2.8 mm
    // where the sinking starts (the input's own kink), 0.2 mm at the passage.
    constexpr double kKneeKinkM = 0.01;
    const Skeleton sk = *make_skeleton(1.75);
    const ReachParams params = sample_reach(3, 0);
    auto corrector = make_ik_corrector()(sk, params);
    REQUIRE(corrector.ok());
    std::vector<PoseVector> frames;
    for (int f = 0; f < kFrames; ++f) {
        Pose p = standing_pose(sk);
        p.root_ws.y() += kHoldAboveM - kSinkPerFrameM * std::max(0, f - kHoldFrames);
        frames.push_back(pack_pose(p));
    }
    REQUIRE((*corrector)->plant_feet(frames, kFps).ok());
    double kink_m = 0;
    Vec3 prev_step = Vec3::Zero();
    for (int f = 2; f < kFrames; ++f) {  // frame 0 is not planted
        const auto knee_ws = [&](int i) {
            return forward_kinematics(sk, *unpack_pose(frames[std::size_t(i)]))
                .position_ws[kRightLeg];
        };
        const Vec3 step = knee_ws(f) - knee_ws(f - 1);
        if (f > 2) kink_m = std::max(kink_m, (step - prev_step).norm());
        prev_step = step;
    }
    INFO("largest change of the knee's step " << kink_m << " m");
    CHECK(kink_m < kKneeKinkM);
    // The ankles stay where they stand.
    const WorldPose standing = forward_kinematics(sk, standing_pose(sk));
    for (int f = 1; f < kFrames; ++f) {
        const WorldPose w = forward_kinematics(sk, *unpack_pose(frames[std::size_t(f)]));
        for (const int ankle : {kLeftFoot, kRightFoot})
            CHECK((w.position_ws[ankle] - standing.position_ws[ankle]).norm() < kFeetPlantedM);
    }
}

TEST_CASE("post-processed synthesis keeps the limits, the clearance and the goal",
          "[nn][post_processing]") {
    const std::vector<Motion> motions = test::synthetic_motions(400, 21);
    const ChainDataset d = *make_chain_dataset(motions);
    // 8 epochs: a rough chain, its errors are what the post-processing is for.
    const NetworkChain chain = test::train_quick(d, test::quick_params(8));

    Rng rng(41);
    std::vector<ReachParams> requests;
    for (int i = 0; i < 24; ++i) requests.push_back(test::random_request(rng));
    SynthesisParams raw;
    raw.fps = 30;
    SynthesisParams post = raw;
    post.corrector = make_ik_corrector();
    const auto a = synthesize(chain, requests, raw);
    const auto b = synthesize(chain, requests, post);
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    int raw_violating = 0;
    for (std::size_t i = 0; i < requests.size(); ++i) {
        const Skeleton sk = *make_skeleton(requests[i].height_m);
        const auto& before = (*a)[i].motion.frames;
        const auto& after = (*b)[i].motion.frames;
        INFO("request " << i);
        raw_violating += max_limit_violation_rad(before) > kLimitToleranceRad;
        CHECK(max_limit_violation_rad(after) < kLimitToleranceRad);
        const double clear_before = min_clearance_m(sk, before);
        const double clear_after = min_clearance_m(sk, after);
        INFO("clearance " << clear_before << " -> " << clear_after);
        if (clear_before >= kMarginM) CHECK(clear_after >= kMarginM);
        CHECK(clear_after >= std::min(clear_before, kMarginM));
        CHECK((*b)[i].after.hand_position_m < kHandOnGoalM);
        CHECK((*b)[i].after.foot_slide_m < kFeetPlantedM);
        CHECK(after.front() == before.front());
        // No pop: the end correction is spread on the minimum-jerk weight, the
        // limit projection is continuous. Measured: the largest change of a
        // frame-to-frame step grows by under 2 mm; a pop of the end
        // correction (10 to 100 mm here) in one frame would be far more.
        const Steps sa = steps_of(sk, before), sb = steps_of(sk, after);
        INFO("step " << sa.step_m << " -> " << sb.step_m << " m, kink " << sa.kink_m << " -> "
                     << sb.kink_m << " m");
        constexpr double kPopM = 0.005;
        CHECK(sb.step_m <= sa.step_m + kPopM);
        CHECK(sb.kink_m <= sa.kink_m + kPopM);
    }
    // The set-up tests something: the rough chain leaves the ranges.
    CHECK(raw_violating > 0);
}

TEST_CASE("post-processing sets the head and free arm as the ground truth does",
          "[nn][post_processing]") {
    // A motion whose head and free arm ride the trunk, as a network trained
    // on the old generator made them: the ground truth with Neck, Head and
    // the left arm kept at standing relative to their parents.
    int tried = 0;
    for (std::uint64_t i = 0; tried < 3; ++i) {
        const ReachParams p = sample_reach(9, i);
        const auto gt = generate_reach(p, GenerateOptions{}, i);
        REQUIRE(gt.ok());
        if (!gt->accepted()) continue;
        ++tried;
        const Motion& truth = gt->motion();
        const Skeleton sk = *make_skeleton(p.height_m);
        const Pose standing = standing_pose(sk);
        Motion stiff = truth;
        for (PoseVector& f : stiff.frames) {
            Pose q = *unpack_pose(f);
            for (int j : {kNeck, kHead, kLeftArm}) q.local[j] = standing.local[j];
            f = pack_pose(q);
        }
        auto corrector = make_ik_corrector()(sk, p);
        REQUIRE(corrector.ok());
        Motion set = stiff;
        REQUIRE((*corrector)->set_body_language(set.frames, truth.fps, gt->timing).ok());
        const auto before = *measure_naturalness(sk, stiff);
        const auto after = *measure_naturalness(sk, set);
        const auto want = *measure_naturalness(sk, truth);
        INFO("request " << i << ": head to goal " << rad_to_deg(before.head_goal_angle_end_rad)
                        << " -> " << rad_to_deg(after.head_goal_angle_end_rad) << " deg (truth "
                        << rad_to_deg(want.head_goal_angle_end_rad) << ")");
        CHECK(after.head_goal_angle_end_rad <= want.head_goal_angle_end_rad + deg_to_rad(1));
        CHECK(after.gaze_leads);
        CHECK(after.free_arm_natural);
        CHECK(set.frames.front() == stiff.frames.front());  // the start pose stays
        // The palm is the reaching body's: not moved.
        const WorldPose a = forward_kinematics(sk, *unpack_pose(set.frames.back()));
        const WorldPose b = forward_kinematics(sk, *unpack_pose(stiff.frames.back()));
        CHECK((palm_position_ws(sk, a) - palm_position_ws(sk, b)).norm() < 1e-6);
    }
}

TEST_CASE("a clip that ends against the body stays at rest on the goal through the settle",
          "[nn][collision]") {
    ReachParams params;
    params.height_m = 1.75;
    params.velocity_mps = 1.0;
    const Skeleton sk = *make_skeleton(params.height_m);
    const Pose start = standing_pose(sk);
    // The right arm pressed across the front of the body and held there: 20
    // frames of travel, then 10 of settle on the same pose, which collides.
    constexpr int kTravel = 20, kSettle = 10;
    constexpr double kFps = 30;
    std::vector<PoseVector> frames;
    for (int f = 0; f <= kTravel + kSettle; ++f) {
        const double w = min_jerk_weight(std::min(1.0, double(f) / kTravel));
        Pose p = start;
        p.local[kRightArm] =
            axis_rotation(1, 0.15 * w) * axis_rotation(2, 0.15 * w) * start.local[kRightArm];
        frames.push_back(pack_pose(p));
    }
    const WorldPose end_w = forward_kinematics(sk, *unpack_pose(frames.back()));
    params.goal_ws = palm_position_ws(sk, end_w);
    params.goal_rot = palm_rotation_ws(end_w);
    REQUIRE(min_clearance_m(sk, {frames.back()}) < kMarginM);  // the end really collides

    auto corrector = make_ik_corrector()(sk, params);
    REQUIRE(corrector.ok());
    ReachTiming timing;
    timing.hand_s = kTravel / kFps;
    timing.settle_s = kSettle / kFps;
    std::vector<PoseVector> pushed = frames;
    REQUIRE((*corrector)->push_apart(pushed, kFps, timing).ok());
    // The travel is pushed apart; the settle moves not at all, whether the
    // push kept the palm on the goal or gave up for the goal's sake.
    CHECK(min_clearance_m(sk, {pushed.begin(), pushed.begin() + kTravel / 2}) >= kMarginM);
    const Vec3 last = palm_position_ws(sk, forward_kinematics(sk, *unpack_pose(pushed.back())));
    CHECK((last - params.goal_ws).norm() < kHandOnGoalM);
    double drift_m = 0;
    for (int f = kTravel; f <= kTravel + kSettle; ++f)
        drift_m = std::max(
            drift_m,
            (palm_position_ws(sk, forward_kinematics(sk, *unpack_pose(pushed[std::size_t(f)]))) -
             last)
                .norm());
    CHECK(drift_m < 1e-5);
}
