#include "core/generate/naturalness.hpp"

#include <catch2/catch.hpp>
#include <functional>

#include "core/forward_kinematics.hpp"
#include "core/mirror.hpp"
#include "core/postures.hpp"

using namespace reachdb;

namespace {
constexpr double kFps = 30;
constexpr int kFrames = 13;  // 0.4 s at 30 fps
// Poses are stored as floats: angles and positions read back within these.
constexpr double kFloatTolRad = 1e-5;
constexpr double kFloatTolM = 1e-5;
constexpr double kFloatTolMps = 1e-3;  // a float metre over a 1/30 s step

const Skeleton& skeleton() {
    static const Skeleton s = *make_skeleton(1.75);
    return s;
}

// A motion of kFrames poses made by pose_at(frame), 1/kFps apart.
Motion make_motion(const std::function<Pose(int)>& pose_at, const Vec3& goal_ws) {
    Motion m;
    m.params.height_m = skeleton().height_m;
    m.params.goal_ws = goal_ws;
    m.fps = kFps;
    m.duration_s = (kFrames - 1) / kFps;
    for (int f = 0; f < kFrames; ++f) m.frames.push_back(pack_pose(pose_at(f)));
    return m;
}

NaturalnessMetrics measure(const Motion& m) {
    auto r = measure_naturalness(skeleton(), m);
    REQUIRE(r.ok());
    return *r;
}

// 0 up to frame `from`, rising linearly to 1 at frame `to`, then 1.
double ramp(int f, int from, int to) {
    return std::clamp(static_cast<double>(f - from) / (to - from), 0.0, 1.0);
}

WorldPose world_of(const Pose& p) { return forward_kinematics(skeleton(), p); }
}  // namespace

TEST_CASE("a still motion: nothing moves, leads or drifts", "[generate][naturalness]") {
    const Pose standing = standing_pose(skeleton());
    const Vec3 palm = palm_position_ws(skeleton(), world_of(standing));
    const NaturalnessMetrics n = measure(make_motion([&](int) { return standing; }, palm));
    CHECK(n.peak_palm_speed_mps == 0);
    CHECK(n.end_palm_speed_mps == 0);
    CHECK(n.end_drift_m == Approx(0).margin(kFloatTolM));
    CHECK(std::isnan(n.gaze_onset_s));
    CHECK(std::isnan(n.hand_onset_s));
    CHECK_FALSE(n.gaze_leads);
    CHECK(n.trunk_lean_rad == 0);
    CHECK(std::isnan(n.trunk_lean_goal_angle_rad));
    // The standing knees are soft (core/postures.hpp kKneeSlackM): flexed
    // as the standing pose has them, not locked.
    CHECK(n.knee_flexion_min_rad ==
          Approx(rotation_angle_between(standing.local[kLeftLeg], Quat::Identity()))
              .margin(kFloatTolRad));
    CHECK(n.knee_flexion_min_rad > deg_to_rad(3));
    CHECK(n.knee_first_step_rad == 0);
    // The standing arm hangs 10 degrees out from vertical (core/postures.cpp).
    CHECK(n.free_arm_from_vertical_max_rad == Approx(deg_to_rad(10)).margin(kFloatTolRad));
    CHECK(n.free_arm_natural);
    CHECK(n.duration_s == Approx((kFrames - 1) / kFps));
}

TEST_CASE("the head turning onto the goal before the hand moves", "[generate][naturalness]") {
    const double yaw_rad = deg_to_rad(30);
    // The head turns from frame 3 to 9; the elbow bends from frame 6 on.
    const auto pose_at = [&](int f) {
        Pose p = standing_pose(skeleton());
        p.local[kHead] = axis_rotation(1, -yaw_rad * ramp(f, 3, 9));  // toward the right (-X)
        p.local[kRightForeArm] =
            p.local[kRightForeArm] * axis_rotation(1, deg_to_rad(40) * ramp(f, 6, 12));
        return p;
    };
    const WorldPose end = world_of(pose_at(kFrames - 1));
    const Vec3 eye = mid_eye_ws(skeleton(), end), facing = head_forward_ws(end);
    REQUIRE(facing.x() < -0.4);  // turned right, by 30 degrees

    SECTION("looking straight at it") {
        const NaturalnessMetrics n = measure(make_motion(pose_at, eye + 0.6 * facing));
        CHECK(n.head_goal_angle_end_rad == Approx(0).margin(kFloatTolRad));
        CHECK(n.gaze_onset_s == Approx(3 / kFps));
        CHECK(n.hand_onset_s == Approx(6 / kFps));
        CHECK(n.gaze_leads);
    }
    SECTION("a goal 20 degrees below the facing") {
        const Vec3 ear_axis = end.rotation_ws[kHead] * Vec3::UnitX();
        const Vec3 below = Eigen::AngleAxisd(deg_to_rad(20), ear_axis) * facing;
        REQUIRE(below.y() < facing.y());
        const NaturalnessMetrics n = measure(make_motion(pose_at, eye + 0.6 * below));
        CHECK(n.head_goal_angle_end_rad == Approx(deg_to_rad(20)).margin(kFloatTolRad));
    }
    SECTION("a head that starts with the hand does not lead") {
        const auto together = [&](int f) {
            Pose p = pose_at(f);
            p.local[kHead] = axis_rotation(1, -yaw_rad * ramp(f, 6, 9));
            return p;
        };
        const NaturalnessMetrics n = measure(make_motion(together, eye + 0.6 * facing));
        CHECK(n.gaze_onset_s == Approx(n.hand_onset_s));
        CHECK_FALSE(n.gaze_leads);
    }
}

TEST_CASE("knees bent by known angles", "[generate][naturalness]") {
    // Left 10 degrees throughout; right 6 at the start, 9 from frame 1 on.
    const auto pose_at = [](int f) {
        Pose p = standing_pose(skeleton());
        p.local[kLeftLeg] = axis_rotation(0, deg_to_rad(10));
        p.local[kRightLeg] = axis_rotation(0, deg_to_rad(f == 0 ? 6 : 9));
        return p;
    };
    const NaturalnessMetrics n = measure(make_motion(pose_at, Vec3(-0.3, 1.0, 0.4)));
    CHECK(n.knee_flexion_min_rad == Approx(deg_to_rad(6)).margin(kFloatTolRad));
    CHECK(n.knee_flexion_end_rad == Approx(deg_to_rad(9.5)).margin(kFloatTolRad));
    CHECK(n.knee_first_step_rad == Approx(deg_to_rad(3)).margin(kFloatTolRad));
}

TEST_CASE("the trunk's lean direction and what the free arm does", "[generate][naturalness]") {
    const double lean_rad = deg_to_rad(30);
    // The spine bends forward (+X rotation tips the chest's up-axis toward +Z) over the motion.
    const auto leaning = [&](int f) {
        Pose p = standing_pose(skeleton());
        p.local[kSpine] = axis_rotation(0, lean_rad * ramp(f, 0, kFrames - 1));
        return p;
    };
    const Vec3 front_goal(0, 0.9, 0.6), back_goal(0, 0.9, -0.5);  // on the midline
    // The left upper arm's world rotation at the start, held or swung back about world X.
    const Quat arm_start_ws = world_of(leaning(0)).rotation_ws[kLeftArm];
    const auto arm_world = [&](double swing_back_rad) {
        return [&, swing_back_rad](int f) {
            Pose p = leaning(f);
            const Quat parent_ws = world_of(p).rotation_ws[kLeftShoulder];
            const Quat swing = axis_rotation(0, swing_back_rad * ramp(f, 0, kFrames - 1));
            p.local[kLeftArm] = parent_ws.inverse() * swing * arm_start_ws;
            return p;
        };
    };

    SECTION("toward a goal in front, the arm carried with the torso") {
        const NaturalnessMetrics n = measure(make_motion(leaning, front_goal));
        CHECK(n.trunk_lean_rad == Approx(lean_rad).margin(kFloatTolRad));
        CHECK(n.trunk_lean_goal_angle_rad == Approx(0).margin(kFloatTolRad));
        CHECK(n.free_arm_from_vertical_max_rad > deg_to_rad(30));
        CHECK_FALSE(n.free_arm_natural);  // a mannequin's arm, along the leaning torso
    }
    SECTION("away from a goal behind") {
        const NaturalnessMetrics n = measure(make_motion(leaning, back_goal));
        CHECK(n.trunk_lean_goal_angle_rad == Approx(kPi).margin(kFloatTolRad));
    }
    SECTION("the arm hanging as the trunk leans") {
        const NaturalnessMetrics n = measure(make_motion(arm_world(0), front_goal));
        CHECK(n.free_arm_from_vertical_max_rad == Approx(deg_to_rad(10)).margin(kFloatTolRad));
        CHECK(n.free_arm_natural);
    }
    SECTION("the arm swinging back beyond where the trunk carries it: counter-motion") {
        // Backward: +X rotation takes the hanging arm's down toward -Z; the
        // trunk's 30 degree lean alone carries it back by 30.
        const NaturalnessMetrics n = measure(make_motion(arm_world(deg_to_rad(45)), front_goal));
        CHECK(n.free_arm_from_vertical_max_rad > kHangingArmRad);
        CHECK(n.free_arm_natural);
    }
    SECTION("the arm swinging forward past 20 degrees is not") {
        const NaturalnessMetrics n = measure(make_motion(arm_world(deg_to_rad(-25)), front_goal));
        CHECK(n.free_arm_from_vertical_max_rad > kHangingArmRad);
        CHECK_FALSE(n.free_arm_natural);
    }
}

TEST_CASE("a hand still moving at the end: speed and drift", "[generate][naturalness]") {
    constexpr double kSpeedMps = 0.1;
    const auto drifting = [&](int f) {
        Pose p = standing_pose(skeleton());
        p.root_ws.x() += kSpeedMps * f / kFps;  // the whole body slides sideways
        return p;
    };
    const Vec3 goal = palm_position_ws(skeleton(), world_of(drifting(kFrames - 1)));
    const NaturalnessMetrics n = measure(make_motion(drifting, goal));
    CHECK(n.end_palm_speed_mps == Approx(kSpeedMps).margin(kFloatTolMps));
    CHECK(n.peak_palm_speed_mps == Approx(kSpeedMps).margin(kFloatTolMps));
    CHECK(n.hand_onset_s == 0);
    // Frames at T - 0.1, ..., T: the palm was 0.1 s * 0.1 m/s off the goal at the window's start.
    CHECK(n.end_drift_m == Approx(kSpeedMps * kEndWindowS).margin(kFloatTolM));
}

TEST_CASE("a left-hand motion is measured as its mirror image", "[generate][naturalness]") {
    const auto pose_at = [](int f) {
        Pose p = standing_pose(skeleton());
        p.local[kSpine] = axis_rotation(2, deg_to_rad(15) * ramp(f, 0, 8));  // lean right (-X)
        p.local[kHead] = axis_rotation(1, deg_to_rad(-20) * ramp(f, 1, 6));
        p.local[kRightForeArm] =
            p.local[kRightForeArm] * axis_rotation(1, deg_to_rad(30) * ramp(f, 4, 12));
        p.local[kLeftLeg] = axis_rotation(0, deg_to_rad(4) * ramp(f, 0, 12));
        return p;
    };
    const Motion right = make_motion(pose_at, Vec3(-0.6, 0.9, 0.3));
    const NaturalnessMetrics a = measure(right), b = measure(mirror_motion(right));
    CHECK(b.head_goal_angle_end_rad == Approx(a.head_goal_angle_end_rad).margin(kFloatTolRad));
    CHECK(b.gaze_onset_s == Approx(a.gaze_onset_s));
    CHECK(b.hand_onset_s == Approx(a.hand_onset_s));
    CHECK(b.gaze_leads == a.gaze_leads);
    CHECK(b.trunk_lean_rad == Approx(a.trunk_lean_rad).margin(kFloatTolRad));
    CHECK(b.trunk_lean_goal_angle_rad == Approx(a.trunk_lean_goal_angle_rad).margin(kFloatTolRad));
    CHECK(b.trunk_lean_goal_angle_rad < deg_to_rad(90));  // leans right, toward the goal
    CHECK(b.free_arm_from_vertical_max_rad ==
          Approx(a.free_arm_from_vertical_max_rad).margin(kFloatTolRad));
    CHECK(b.knee_flexion_end_rad == Approx(a.knee_flexion_end_rad).margin(kFloatTolRad));
    CHECK(b.end_drift_m == Approx(a.end_drift_m).margin(kFloatTolM));
}

TEST_CASE("a motion of one frame is an error", "[generate][naturalness]") {
    Motion m;
    m.frames.push_back(pack_pose(standing_pose(skeleton())));
    m.duration_s = 0.1;
    const auto r = measure_naturalness(skeleton(), m);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().kind == ErrorKind::kInvalidInput);
    CHECK_THAT(r.error().message, Catch::Contains("1 frames"));
}
