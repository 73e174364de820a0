// The body around the hand (issue 13): gaze, trunk, free arm, knees, timing.
#include "core/generate/body_language.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "core/generate/motion_metrics.hpp"
#include "core/generate/reach_generator.hpp"
#include "core/generate/reach_sampler.hpp"
#include "core/postures.hpp"

using namespace reachdb;

namespace {
constexpr double kHeightM = 1.75;

ReachParams reach_to(const Vec3& offset_from_shoulder, double velocity_mps = 1.2) {
    ReachParams p;
    p.height_m = kHeightM;
    p.velocity_mps = velocity_mps;
    const Skeleton s = *make_skeleton(p.height_m);
    const WorldPose w = forward_kinematics(s, standing_pose(s));
    p.goal_ws = w.position_ws[kRightArm] + offset_from_shoulder;
    p.goal_rot = make_reach_workspace(p.height_m)->natural_rotation(p.goal_ws);
    return p;
}

Motion generated(const ReachParams& p) {
    const auto out = generate_reach(p, {}, 1);
    REQUIRE(out.ok());
    if (!out->accepted()) FAIL(out->rejected().detail);
    return out->motion();
}

double angle_between(const Vec3& a, const Vec3& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

std::vector<WorldPose> frames_ws(const Motion& m) {
    const Skeleton s = *make_skeleton(m.params.height_m);
    std::vector<WorldPose> w;
    for (const PoseVector& f : m.frames) w.push_back(forward_kinematics(s, *unpack_pose(f)));
    return w;
}

double knee_flexion_rad(const Quat& knee) { return rotation_angle_between(knee, Quat::Identity()); }
}  // namespace

TEST_CASE("the standing knees are soft and soft planting keeps them as they are",
          "[generate][body]") {
    const ReachBody body = *make_reach_body(kHeightM);
    for (int knee : {kLeftLeg, kRightLeg}) {
        CHECK(knee_flexion_rad(body.standing.local[knee]) > deg_to_rad(5));
        CHECK(knee_flexion_rad(body.standing.local[knee]) < deg_to_rad(12));
    }
    // Feet flat on the floor, where the straight-legged T-pose stands them.
    const WorldPose rest = forward_kinematics(body.skeleton, rest_pose(body.skeleton));
    for (int foot : {kLeftFoot, kRightFoot}) {
        CHECK((body.standing_world.position_ws[foot] - rest.position_ws[foot]).norm() < 1e-9);
        CHECK(rotation_angle_between(body.standing_world.rotation_ws[foot], Quat::Identity()) <
              1e-9);
    }
    Pose planted = body.standing;
    REQUIRE(plant_legs(body, planted));
    CHECK((planted.root_ws - body.standing.root_ws).norm() < 1e-9);
    CHECK(rotation_angle_between(planted.local[kLeftLeg], body.standing.local[kLeftLeg]) < 1e-6);
}

TEST_CASE("the head turns toward the goal before the hand moves and ends looking at it",
          "[generate][body][gaze]") {
    // Low in front and to the right: a gaze shift of about 60 degrees.
    const Motion m = generated(reach_to(Vec3(-0.05, -0.75, 0.4)));
    const Skeleton s = *make_skeleton(kHeightM);
    const auto w = frames_ws(m);
    const Vec3 eye = mid_eye_ws(s, w.back());
    const Vec3 look = w.back().rotation_ws[kHead] * Vec3::UnitZ();
    const double off = std::acos(look.dot((m.params.goal_ws - eye).normalized()));
    CHECK(off < deg_to_rad(30));  // the p95 bound; the neck's range takes the rest
    // Onsets: the first frame whose head has turned 0.5 deg, whose palm has moved 1 mm.
    constexpr double kTurnedRad = deg_to_rad(0.5);
    constexpr double kMovedM = 0.001;
    int head = -1, hand = -1;
    for (int f = 0; f < int(w.size()); ++f) {
        if (head < 0 &&
            rotation_angle_between(w[f].rotation_ws[kHead], w[0].rotation_ws[kHead]) > kTurnedRad)
            head = f;
        if (hand < 0 && (palm_position_ws(s, w[f]) - palm_position_ws(s, w[0])).norm() > kMovedM)
            hand = f;
    }
    REQUIRE(head > 0);
    REQUIRE(hand > 0);
    CHECK(head < hand);
}

TEST_CASE("a goal low behind the hip is looked at over the front, the head turning smoothly",
          "[generate][body][gaze]") {
    // Nearly straight below the eyes and a little behind them, to the right:
    // the goal's azimuth flips with a centimetre of the eyes' position, and a
    // head turned by azimuth and elevation turned left round toward it and
    // popped 60-140 deg in one frame where the neck's range clamped it.
    const Skeleton s = *make_skeleton(2.0);
    Pose p = standing_pose(s);
    const WorldPose standing = forward_kinematics(s, p);
    const Vec3 goal(-0.25, 0.74, -0.09);
    const BodyLanguageOptions o;
    const Quat start = standing.rotation_ws[kHead];
    const Vec3 eye = mid_eye_ws(s, standing);
    for (double dx_m : {-0.02, 0.0, 0.02}) {  // the eyes a little to either side
        const Quat end = gaze_end_rotation_ws(start, eye + Vec3(dx_m, 0, 0), goal, o);
        const Vec3 look = end * Vec3::UnitZ();
        INFO("eyes moved " << dx_m << " m, facing " << look.transpose());
        CHECK(look.x() < 0);  // toward the goal's side
        CHECK(look.z() > 0);  // over the front, not turned round
        CHECK(std::asin(-look.y()) <= deg_to_rad(75) + 1e-9);
    }
    // Along the turn, with the trunk turned and bent toward the goal as a
    // reach to it bends it, the head's world rotation moves by small steps.
    p.local[kSpine2] = axis_rotation(1, deg_to_rad(-20)) * axis_rotation(2, deg_to_rad(-20));
    const Quat end = gaze_end_rotation_ws(start, eye, goal, o);
    Quat previous = start;
    double largest_rad = 0;
    constexpr int kSteps = 30;
    for (int k = 1; k <= kSteps; ++k) {
        Pose q = p;
        set_head_rotation(q, start.slerp(double(k) / kSteps, end));
        const Quat head_ws = forward_kinematics(s, q).rotation_ws[kHead];
        if (k > 1) largest_rad = std::max(largest_rad, rotation_angle_between(head_ws, previous));
        previous = head_ws;
    }
    CHECK(largest_rad < deg_to_rad(10));
}

TEST_CASE("a low reach bends the trunk toward the goal and the free arm keeps hanging",
          "[generate][body][trunk]") {
    const Motion m = generated(reach_to(Vec3(-0.05, -0.75, 0.4)));
    const auto w = frames_ws(m);
    const Vec3 up0 = w.front().rotation_ws[kSpine2] * Vec3::UnitY();
    const Vec3 up = w.back().rotation_ws[kSpine2] * Vec3::UnitY();
    REQUIRE(std::acos(up.dot(up0)) > deg_to_rad(10));
    const Vec3 to_goal = m.params.goal_ws - w.front().position_ws[kHips];
    const Vec3 lean = up - up0;
    CHECK(lean.x() * to_goal.x() + lean.z() * to_goal.z() > 0);  // toward, not away
    // The hips go back (or stay), they do not slide toward the goal.
    constexpr double kFloatM = 1e-6;  // float storage of the pose vector
    CHECK(w.back().position_ws[kHips].z() <=
          w.front().position_ws[kHips].z() + 0.01 * kHeightM + kFloatM);
    double worst = 0;
    for (const WorldPose& f : w) {
        const Vec3 arm = (f.position_ws[kLeftForeArm] - f.position_ws[kLeftArm]).normalized();
        worst = std::max(worst, std::acos(-arm.y()));
    }
    CHECK(worst < deg_to_rad(20));
    // The knees bend for the low goal, more than standing.
    const Pose end = *unpack_pose(m.frames.back());
    CHECK(knee_flexion_rad(end.local[kRightLeg]) > deg_to_rad(15));
}

TEST_CASE("no knee locks straight in any frame", "[generate][body][knees]") {
    for (const Vec3& offset : {Vec3(-0.1, -0.05, 0.45), Vec3(-0.05, 0.35, 0.3),
                               Vec3(-0.45, -0.4, 0.1), Vec3(-0.05, -0.75, 0.4)}) {
        const Motion m = generated(reach_to(offset));
        for (const PoseVector& f : m.frames) {
            const Pose p = *unpack_pose(f);
            CHECK(knee_flexion_rad(p.local[kLeftLeg]) > deg_to_rad(3));
            CHECK(knee_flexion_rad(p.local[kRightLeg]) > deg_to_rad(3));
        }
    }
}

TEST_CASE("short fast reaches are not flicks: Fitts's law sets a floor, the hand settles",
          "[generate][body][timing]") {
    ReachTimingOptions o;
    // 10 cm at 2 m/s would take 0.094 s on the minimum-jerk rule alone.
    const ReachTiming t = plan_reach_timing(0.10, 2.0, 0.15, o);
    CHECK(t.hand_s == Approx(fitts_duration_s(0.10, o)));
    CHECK(t.hand_s > 0.3);
    CHECK(t.peak_speed_mps(0.10) < 1.0);
    // A long slow reach keeps its requested speed.
    const ReachTiming slow = plan_reach_timing(0.6, 0.8, 0.15, o);
    CHECK(slow.peak_speed_mps(0.6) == Approx(0.8));
    // The trunk is ahead of the hand and done before it.
    CHECK(slow.trunk_phase(slow.lead_s + 0.5 * slow.hand_s) > 0.5);
    CHECK(slow.trunk_phase(slow.lead_s + (1 - o.trunk_lead_fraction) * slow.hand_s) == Approx(1.0));

    const Motion m = generated(reach_to(Vec3(-0.1, -0.05, 0.45)));
    const Skeleton s = *make_skeleton(kHeightM);
    const auto palm = *palm_trajectory_ws(s, m);
    const std::size_t n = palm.size();
    CHECK((palm[n - 1] - palm[n - 2]).norm() * m.fps < 0.03);  // at rest at the end
    for (std::size_t f = 0; f < n; ++f)
        if (double(n - 1 - f) / m.fps <= 0.1) CHECK((palm[f] - m.params.goal_ws).norm() < 0.001);
}

TEST_CASE("a free arm that cannot hang swings away from the goal, not with the trunk",
          "[generate][body][arm]") {
    const Skeleton s = *make_skeleton(kHeightM);
    const Pose standing = standing_pose(s);
    const Quat standing_arm_ws = forward_kinematics(s, standing).rotation_ws[kLeftArm];
    // The trunk bent 30 deg sideways toward a goal on the right (-X): about +Z.
    Pose bent = standing;
    bent.local[kSpine] = axis_rotation(2, deg_to_rad(-30)) * bent.local[kSpine];
    const Quat chest_turn = chest_rotation_ws(bent) * chest_rotation_ws(standing).conjugate();
    const auto upper_arm = [&](const Pose& p) {
        const WorldPose w = forward_kinematics(s, p);
        return Vec3((w.position_ws[kLeftForeArm] - w.position_ws[kLeftArm]).normalized());
    };
    Pose carried = bent;
    hang_free_arm(carried, {standing_arm_ws, 1.0, 0.0, Vec3::Zero()}, chest_turn);
    Pose hanging = bent;
    hang_free_arm(hanging, {standing_arm_ws, 0.0, 0.0, Vec3::Zero()}, chest_turn);
    CHECK(angle_between(upper_arm(hanging), upper_arm(standing)) < deg_to_rad(0.5));
    const Vec3 away = Vec3::UnitX();  // the goal is on the right
    for (double counter : {0.35, 0.6, 1.0}) {
        Pose swung = bent;
        hang_free_arm(swung, {standing_arm_ws, 0.0, counter, away}, chest_turn);
        const Vec3 d = upper_arm(swung) - upper_arm(carried);
        const double swing = angle_between(upper_arm(swung), upper_arm(carried));
        INFO("counter swing " << counter << ": " << rad_to_deg(swing) << " deg");
        CHECK(swing >= deg_to_rad(8) - 1e-6);   // at least the early swing
        CHECK(swing <= deg_to_rad(15) + 1e-6);  // at most the cap
        CHECK(d.x() > 0);                       // away from the goal
    }
}
