#include "core/generate/body_language.hpp"

#include <algorithm>
#include <cmath>

#include "core/euler.hpp"
#include "core/generate/min_jerk.hpp"
#include "core/joint_limits.hpp"
#include "core/text.hpp"

namespace reachdb {

Quat chest_rotation_ws(const Pose& p) {
    return p.local[kHips] * p.local[kSpine] * p.local[kSpine1] * p.local[kSpine2];
}

Status BodyLanguageOptions::validate() const {
    if (!std::isfinite(gaze_lead_s) || gaze_lead_s < 0 || gaze_lead_s > 1)
        return Error{cat("gaze lead ", gaze_lead_s, " s is out of range: valid is 0 to 1 s")};
    if (!std::isfinite(eye_only_rad) || eye_only_rad < 0 || eye_only_rad > deg_to_rad(45))
        return Error{cat("eye-only gaze range ", rad_to_deg(eye_only_rad),
                         " deg is out of range: valid is 0 to 45 deg")};
    for (double f : {head_share, head_turn_fraction, free_arm_follow})
        if (!std::isfinite(f) || f < 0 || f > 1)
            return Error{cat("body-language fraction ", f, " is out of range: valid is 0 to 1")};
    if (!std::isfinite(min_head_turn_s) || min_head_turn_s <= 0 || min_head_turn_s > 2)
        return Error{
            cat("shortest head turn ", min_head_turn_s, " s is out of range: valid is (0, 2] s")};
    return {};
}

// The head faces at most this far above or below the horizontal (the neck's
// 45 deg and a leaning trunk; the eyes look further), found to 1/16/1024 of the turn.
constexpr double kMaxElevationRad = deg_to_rad(75);
constexpr int kElevationSteps = 16, kElevationBisections = 10;

Quat gaze_end_rotation_ws(const Quat& start_ws, const Vec3& eye_ws, const Vec3& goal_ws,
                          const BodyLanguageOptions& o) {
    const Vec3 to_goal = goal_ws - eye_ws;
    constexpr double kAtTheEyesM = 1e-6;  // a goal at the eyes has no direction
    if (to_goal.norm() < kAtTheEyesM) return start_ws;
    const Vec3 forward = start_ws * Vec3::UnitZ();
    const Vec3 d = to_goal.normalized();
    const double shift = std::acos(std::clamp(forward.dot(d), -1.0, 1.0));
    if (shift <= o.eye_only_rad) return start_ws;
    // The head's share of the shift, along the great circle from its facing
    // to the goal (the shortest turn), no further than kMaxElevationRad up or
    // down: a goal below and behind the eyes is looked at over the front, not
    // by turning round, and the facing never passes the vertical, where its
    // turn about the vertical is undefined.
    const Vec3 normal = forward.cross(d);
    constexpr double kParallel = 1e-9;  // a goal straight behind: no great circle
    if (normal.norm() < kParallel) return start_ws;
    const Vec3 axis = normal.normalized();
    const auto elevation = [](const Vec3& v) {
        return std::atan2(v.y(), std::hypot(v.x(), v.z()));
    };
    const auto facing = [&](double angle_rad) {
        return Eigen::AngleAxisd(angle_rad, axis) * forward;
    };
    double head = o.head_share * (shift - o.eye_only_rad);
    // The first angle along the circle past the bound: a step that crosses
    // it, then bisection within the step (beyond the circle's lowest point
    // the elevation falls again, so the end alone does not tell).
    const auto beyond = [&](double angle_rad) {
        return std::abs(elevation(facing(angle_rad))) > kMaxElevationRad;
    };
    for (int k = 1; k <= kElevationSteps; ++k) {
        double hi = head * k / kElevationSteps;
        if (!beyond(hi)) continue;
        double lo = head * (k - 1) / kElevationSteps;
        for (int i = 0; i < kElevationBisections; ++i) {
            const double mid = 0.5 * (lo + hi);
            (beyond(mid) ? hi : lo) = mid;
        }
        head = lo;
        break;
    }
    // As a Fick gimbal (azimuth about the vertical, then elevation): the head
    // turns and nods, it does not roll. +X turns +Z down, so an elevation up
    // is a negative turn about X.
    const Vec3 f = facing(head);
    return (axis_rotation(1, std::atan2(f.x(), f.z())) * axis_rotation(0, -elevation(f)))
        .normalized();
}

namespace {
// Neck and Head from their own Euler angles (each joint's order, 3 + 3).
using CervicalAngles = Eigen::Matrix<double, 6, 1>;
Quat cervical_rotation(const CervicalAngles& a) {
    return quat_from_euler(a.head<3>(), joint_limits(kNeck).order) *
           quat_from_euler(a.tail<3>(), joint_limits(kHead).order);
}

// Where the wanted turn is beyond the cervical range, the facing nearest
// the wanted one within it: a few damped Gauss-Newton steps on the six
// angles, bounded by their ranges, from the clamped split. The lateral bend
// lets a head turned toward a low goal beside the hip tilt further down
// toward it, as people do; the damping keeps the tilt about the facing
// (which the facing does not decide) where the clamped split had it.
CervicalAngles nearest_facing(CervicalAngles a, const Vec3& facing) {
    const JointLimits& neck = joint_limits(kNeck);
    const JointLimits& head = joint_limits(kHead);
    CervicalAngles lo, hi;
    lo << neck.min_rad, head.min_rad;
    hi << neck.max_rad, head.max_rad;
    const CervicalAngles start = a;
    constexpr int kSteps = 8;
    constexpr double kDamping = 1e-3;  // per rad^2 of change, against facing errors ~ rad^2
    constexpr double kDerivativeStep = 1e-6;
    for (int step = 0; step < kSteps; ++step) {
        const Vec3 e = cervical_rotation(a) * Vec3::UnitZ() - facing;
        Eigen::Matrix<double, 3, 6> j;
        for (int i = 0; i < 6; ++i) {
            CervicalAngles b = a;
            b[i] += kDerivativeStep;
            j.col(i) = (cervical_rotation(b) * Vec3::UnitZ() - facing - e) / kDerivativeStep;
        }
        const Eigen::Matrix<double, 6, 6> m =
            j.transpose() * j + kDamping * Eigen::Matrix<double, 6, 6>::Identity();
        const CervicalAngles g = j.transpose() * e + kDamping * (a - start);
        a = (a - m.ldlt().solve(g)).cwiseMax(lo).cwiseMin(hi);
    }
    return a;
}
}  // namespace

void set_head_rotation(Pose& p, const Quat& head_ws) {
    const Quat cervical = canonical(chest_rotation_ws(p).conjugate() * head_ws);
    const Quat half = Quat::Identity().slerp(0.5, cervical);
    p.local[kNeck] = clamp_to_limits(kNeck, half);
    p.local[kHead] = clamp_to_limits(kHead, (p.local[kNeck].conjugate() * cervical).normalized());
    // Within the range the split is exact; beyond it, face as near the goal as the range allows.
    constexpr double kExactRad = 1e-9;
    if (rotation_angle_between(p.local[kNeck] * p.local[kHead], cervical) < kExactRad) return;
    CervicalAngles a;
    a << angles_nearest_range(kNeck, p.local[kNeck]), angles_nearest_range(kHead, p.local[kHead]);
    a = nearest_facing(a, cervical * Vec3::UnitZ());
    p.local[kNeck] = quat_from_euler(a.head<3>(), joint_limits(kNeck).order);
    p.local[kHead] = quat_from_euler(a.tail<3>(), joint_limits(kHead).order);
}

// A counterbalancing arm swings no further than this beyond the trunk's carry
// (a deep lateral bend would otherwise lift it above the horizontal).
constexpr double kMaxCounterSwingRad = deg_to_rad(15);
constexpr double kEarlySwingRad = deg_to_rad(8);

void hang_free_arm(Pose& p, const FreeArm& arm, const Quat& chest_turn_ws) {
    // Only the upper arm's direction moves: the arm carried with the trunk
    // is swung (the shortest turn, no twist about the arm) back toward its
    // standing direction, or away from the goal. Its twist stays the carried
    // one, which keeps the shoulder's axial rotation where the standing pose
    // has it.
    const Vec3 axis_ls = Vec3::UnitX();  // the left arm points along +X in the T-pose
    const Quat carried_ws = chest_turn_ws * arm.standing_arm_ws;
    const Vec3 carried = carried_ws * axis_ls, hanging = arm.standing_arm_ws * axis_ls;
    Quat swing = Quat::Identity().slerp(1 - arm.follow, Quat::FromTwoVectors(carried, hanging));
    if (arm.counter_swing > 0) {
        // The swing away begins with the carry, as large as it at first (up
        // to kEarlySwingRad), so the arm leaves the hanging cone already
        // swinging, then grows as counter_swing of it.
        const double carry_rad = std::acos(std::clamp(carried.dot(hanging), -1.0, 1.0));
        const double swing_rad =
            std::min(kMaxCounterSwingRad,
                     std::max(arm.counter_swing * carry_rad, std::min(carry_rad, kEarlySwingRad)));
        const Vec3 axis = carried.cross(arm.away_ws);
        constexpr double kParallel = 1e-9;  // an arm along the away direction has no swing axis
        swing = axis.norm() < kParallel ? Quat::Identity()
                                        : Quat(Eigen::AngleAxisd(swing_rad, axis.normalized()));
    }
    const Quat girdle_ws = chest_rotation_ws(p) * p.local[kLeftShoulder];
    p.local[kLeftArm] = clamp_to_limits(
        kLeftArm, canonical(girdle_ws.conjugate() * swing * carried_ws).normalized());
}

Pose BodyLanguage::apply(const Pose& reaching, double t_s) const {
    Pose p = reaching;
    set_head_rotation(p, head_start_ws.slerp(min_jerk_fraction(t_s / head_turn_s), head_end_ws));
    hang_free_arm(p, free_arm, chest_rotation_ws(p));
    return p;
}

BodyLanguage plan_body_language(const Skeleton& skeleton, const WorldPose& standing,
                                const WorldPose& end, const Vec3& goal_ws,
                                const ReachTiming& timing, const BodyLanguageOptions& o) {
    BodyLanguage b;
    b.head_start_ws = standing.rotation_ws[kHead];
    b.free_arm.standing_arm_ws = standing.rotation_ws[kLeftArm];
    b.free_arm.follow = o.free_arm_follow;
    Vec3 to_goal = goal_ws - standing.position_ws[kHips];
    to_goal.y() = 0;
    if (to_goal.norm() > 0) b.free_arm.away_ws = -to_goal.normalized();
    b.head_turn_s =
        std::min(timing.duration_s(),
                 std::max(o.min_head_turn_s, timing.lead_s + o.head_turn_fraction * timing.hand_s));
    b.head_end_ws = gaze_end_rotation_ws(b.head_start_ws, mid_eye_ws(skeleton, end), goal_ws, o);
    return b;
}

}  // namespace reachdb
