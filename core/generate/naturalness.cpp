#include "core/generate/naturalness.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/forward_kinematics.hpp"
#include "core/mirror.hpp"
#include "core/text.hpp"

namespace reachdb {

namespace {
// Angle between two vectors, accurate near 0 and pi (no acos); 0 for a zero vector.
double angle_between(const Vec3& a, const Vec3& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

Vec3 horizontal(const Vec3& v) { return Vec3(v.x(), 0, v.z()); }

// Rotation angle of a unit quaternion, accurate near 0 (no acos).
double rotation_angle(const Quat& q) { return 2 * std::atan2(q.vec().norm(), std::abs(q.w())); }

// Time of frame f: frames are 1/fps apart, the last one at the duration.
double frame_time_s(const Motion& m, std::size_t f) {
    return std::min(static_cast<double>(f) / m.fps, m.duration_s);
}

// The first frame whose step speed exceeds kOnsetFractionOfPeak of the
// largest, as a time; NaN when the largest is below still_speed.
double onset_s(const Motion& m, const std::vector<double>& step_speed, double still_speed) {
    const double peak = *std::max_element(step_speed.begin(), step_speed.end());
    if (!(peak >= still_speed)) return NAN;
    for (std::size_t f = 0; f < step_speed.size(); ++f)
        if (step_speed[f] > kOnsetFractionOfPeak * peak) return frame_time_s(m, f);
    return NAN;
}

struct FrameFigures {
    Vec3 palm_ws, chest_up_ws, free_upper_arm_ws, facing_ws, eye_ws, hips_ws;
    Quat chest_ws;
    double knee_rad[2];
};

FrameFigures frame_figures(const Skeleton& sk, const Pose& pose) {
    const WorldPose w = forward_kinematics(sk, pose);
    FrameFigures f;
    f.palm_ws = palm_position_ws(sk, w);
    f.chest_ws = w.rotation_ws[kSpine2];
    f.chest_up_ws = f.chest_ws * Vec3::UnitY();
    f.free_upper_arm_ws = (w.position_ws[kLeftForeArm] - w.position_ws[kLeftArm]).normalized();
    f.facing_ws = head_forward_ws(w);
    f.eye_ws = mid_eye_ws(sk, w);
    f.hips_ws = w.position_ws[kHips];
    f.knee_rad[0] = rotation_angle(pose.local[kLeftLeg]);
    f.knee_rad[1] = rotation_angle(pose.local[kRightLeg]);
    return f;
}
}  // namespace

Result<NaturalnessMetrics> measure_naturalness(const Skeleton& skeleton, const Motion& motion) {
    if (motion.frames.size() < 2)
        return Error{
            cat("motion has ", motion.frames.size(), " frames: naturalness needs at least 2")};
    if (!(motion.fps > 0) || !(motion.duration_s > 0))
        return Error{cat("motion fps ", motion.fps, " and duration ", motion.duration_s,
                         " s: both must be > 0")};
    const Motion& m = motion;
    // Every figure speaks of a right-hand reach; a left-hand one is measured in the mirror.
    const bool mirrored = m.hand == Hand::kLeft;
    std::vector<FrameFigures> frames;
    frames.reserve(m.frames.size());
    for (const PoseVector& v : m.frames) {
        auto pose = unpack_pose(mirrored ? mirror_pose(v) : v);
        REACHDB_TRY(pose);
        frames.push_back(frame_figures(skeleton, *pose));
    }
    const Vec3 goal = mirrored ? mirror_point(m.params.goal_ws) : m.params.goal_ws;
    const FrameFigures& first = frames.front();
    const FrameFigures& last = frames.back();
    NaturalnessMetrics out;
    out.duration_s = m.duration_s;

    // Step speeds: palm (m/s) and head facing (rad/s), frame f to f + 1.
    const std::size_t steps = frames.size() - 1;
    std::vector<double> palm_speed(steps), head_speed(steps);
    for (std::size_t f = 0; f < steps; ++f) {
        const double dt = frame_time_s(m, f + 1) - frame_time_s(m, f);
        const double inv_dt = dt > 0 ? 1 / dt : 0;  // a repeated time has no speed
        palm_speed[f] = (frames[f + 1].palm_ws - frames[f].palm_ws).norm() * inv_dt;
        head_speed[f] = angle_between(frames[f + 1].facing_ws, frames[f].facing_ws) * inv_dt;
    }
    out.peak_palm_speed_mps = *std::max_element(palm_speed.begin(), palm_speed.end());
    out.end_palm_speed_mps = palm_speed.back();
    out.hand_onset_s = onset_s(m, palm_speed, 0);
    out.gaze_onset_s = onset_s(m, head_speed, kStillHeadRadps);
    out.gaze_leads = out.gaze_onset_s < out.hand_onset_s;  // false when either is NaN
    out.head_goal_angle_end_rad = angle_between(last.facing_ws, goal - last.eye_ws);

    // Trunk lean: the largest, and its horizontal direction against the goal's.
    std::size_t most = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const double lean = angle_between(frames[f].chest_up_ws, first.chest_up_ws);
        if (lean > out.trunk_lean_rad) out.trunk_lean_rad = lean, most = f;
    }
    if (out.trunk_lean_rad >= kTrunkLeanJudgedRad)
        out.trunk_lean_goal_angle_rad =
            angle_between(horizontal(frames[most].chest_up_ws - first.chest_up_ws),
                          horizontal(goal - first.hips_ws));

    // Free arm: hanging, or swinging of its own away from the goal.
    const Vec3 goal_dir = horizontal(goal - first.hips_ws);
    for (const FrameFigures& f : frames) {
        const double from_down = angle_between(f.free_upper_arm_ws, -Vec3::UnitY());
        out.free_arm_from_vertical_max_rad =
            std::max(out.free_arm_from_vertical_max_rad, from_down);
        if (from_down <= kHangingArmRad) continue;
        const Vec3 carried = f.chest_ws * first.chest_ws.inverse() * first.free_upper_arm_ws;
        // Deliberate: the arm's own swing accounts for its angle beyond
        // hanging, or is plainly more than jitter.
        const bool swung = angle_between(f.free_upper_arm_ws, carried) >=
                           std::min(kDeliberateSwingRad, from_down - kHangingArmRad);
        if (!(swung && horizontal(f.free_upper_arm_ws - carried).dot(goal_dir) < 0))
            out.free_arm_natural = false;
    }

    // Knees.
    out.knee_flexion_min_rad = INFINITY;
    for (const FrameFigures& f : frames)
        out.knee_flexion_min_rad =
            std::min({out.knee_flexion_min_rad, f.knee_rad[0], f.knee_rad[1]});
    out.knee_flexion_end_rad = 0.5 * (last.knee_rad[0] + last.knee_rad[1]);
    for (int k = 0; k < 2; ++k)
        out.knee_first_step_rad =
            std::max(out.knee_first_step_rad, std::abs(frames[1].knee_rad[k] - first.knee_rad[k]));

    // The settled end: the palm's distance from the goal over the last kEndWindowS.
    // A frame counts when its time is within the window up to rounding.
    constexpr double kTimeRoundingS = 1e-9;
    for (std::size_t f = 0; f < frames.size(); ++f)
        if (frame_time_s(m, f) >= m.duration_s - kEndWindowS - kTimeRoundingS)
            out.end_drift_m = std::max(out.end_drift_m, (frames[f].palm_ws - goal).norm());
    return out;
}

}  // namespace reachdb
