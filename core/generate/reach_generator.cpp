#include "core/generate/reach_generator.hpp"

#include <algorithm>
#include <cmath>

#include "core/generate/min_jerk.hpp"
#include "core/generate/motion_metrics.hpp"
#include "core/text.hpp"

namespace reachdb {

namespace {
double smoothstep(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3 - 2 * x);
}

// Comfortable posture of the null-space pull: standing trunk, elbow half bent
// and the upper arm lowered a little forward, as in relaxed reaching.
ActiveConfig comfort_config(const ReachBody& body) {
    ActiveConfig c = body.standing_config;
    c[kDofShoulder + 0] = deg_to_rad(30);  // forward
    c[kDofShoulder + 1] = deg_to_rad(50);  // down
    c[kDofElbow + 0] = deg_to_rad(45);
    return clamp_to_bounds(body, c);
}

Rejected reject(RejectReason r, std::string detail) { return {r, std::move(detail)}; }

// Configurations along a path with palm arc length, for retiming.
struct TimedPath {
    std::vector<ActiveConfig> configs;
    std::vector<double> arc_m;  // cumulative palm path length at each config
};

TimedPath densify(const ReachBody& body, const std::vector<ActiveConfig>& path, double max_step) {
    TimedPath t;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        const int steps =
            std::max(1, static_cast<int>(std::ceil((path[i + 1] - path[i]).norm() / max_step)));
        for (int k = 0; k < steps; ++k)
            t.configs.push_back(path[i] + (path[i + 1] - path[i]) * (double(k) / steps));
    }
    t.configs.push_back(path.back());
    Vec3 prev = Vec3::Zero();
    double arc = 0;
    for (std::size_t i = 0; i < t.configs.size(); ++i) {
        const Vec3 palm = palm_position_ws(body.skeleton, pose_body(body, t.configs[i]).world);
        if (i > 0) arc += (palm - prev).norm();
        t.arc_m.push_back(arc);
        prev = palm;
    }
    return t;
}

// Palm path length over the straight distance of its ends.
double palm_straightness(const ReachBody& body, const TimedPath& t) {
    const Vec3 a = palm_position_ws(body.skeleton, pose_body(body, t.configs.front()).world);
    const Vec3 b = palm_position_ws(body.skeleton, pose_body(body, t.configs.back()).world);
    constexpr double kNoTravelM = 1e-6;  // as motion_metrics: no distance, no straightness
    const double d = (b - a).norm();
    return d > kNoTravelM ? t.arc_m.back() / d : 1.0;
}

ActiveConfig config_at_arc(const TimedPath& t, double arc) {
    const auto it = std::upper_bound(t.arc_m.begin(), t.arc_m.end(), arc);
    if (it == t.arc_m.begin()) return t.configs.front();
    if (it == t.arc_m.end()) return t.configs.back();
    const std::size_t i = static_cast<std::size_t>(it - t.arc_m.begin()) - 1;
    const double span = t.arc_m[i + 1] - t.arc_m[i];
    const double f = span > 0 ? (arc - t.arc_m[i]) / span : 0.0;
    return t.configs[i] + f * (t.configs[i + 1] - t.configs[i]);
}
}  // namespace

std::string_view reject_reason_name(RejectReason r) {
    switch (r) {
        case RejectReason::kUnreachable:
            return "unreachable";
        case RejectReason::kIkNotConverged:
            return "ik-not-converged";
        case RejectReason::kGoalCollision:
            return "goal-collision";
        case RejectReason::kUnbalanced:
            return "unbalanced";
        case RejectReason::kLegLimits:
            return "leg-limits";
        case RejectReason::kPlannerFailed:
            return "planner-failed";
        case RejectReason::kFrameCheck:
            return "frame-check";
    }
    return "";
}

Status GenerateOptions::validate() const {
    if (!std::isfinite(fps) || fps < 1 || fps > 1000)
        return Error{cat("fps ", fps, " is out of range: valid is 1 to 1000")};
    if (!std::isfinite(clearance_margin_m) || clearance_margin_m < 0 || clearance_margin_m > 0.05)
        return Error{cat("clearance margin ", clearance_margin_m,
                         " m is out of range: valid is 0 to 0.05 m")};
    if (!(position_tolerance_m > 0) || !(rotation_tolerance_rad > 0) ||
        !std::isfinite(position_tolerance_m) || !std::isfinite(rotation_tolerance_rad))
        return Error{cat("acceptance tolerances (", position_tolerance_m, " m, ",
                         rotation_tolerance_rad, " rad) must be positive")};
    if (!std::isfinite(max_speed_deviation) || max_speed_deviation <= 0)
        return Error{cat("speed deviation bound ", max_speed_deviation,
                         " is invalid: valid is a positive fraction of the peak speed")};
    if (!std::isfinite(trunk_onset) || !std::isfinite(trunk_full) || trunk_onset < 0 ||
        trunk_full <= trunk_onset)
        return Error{cat("trunk onset ", trunk_onset, " and full ", trunk_full,
                         " must satisfy 0 <= onset < full (fractions of arm reach)")};
    REACHDB_TRY(ik.validate());
    REACHDB_TRY(planner.validate());
    REACHDB_TRY(pelvis.validate());
    return {};
}

double arm_reach_m(const Skeleton& s) {
    return s.offset_ls[kRightForeArm].norm() + s.offset_ls[kRightHand].norm() +
           s.end_site_ls[kRightHand].norm();
}

Result<ReachOutcome> generate_reach(const ReachParams& params, const GenerateOptions& options,
                                    std::uint64_t seed) {
    REACHDB_TRY(params.validate());
    REACHDB_TRY(options.validate());
    auto body = make_reach_body(params.height_m, options.pelvis);
    REACHDB_TRY(body);
    return generate_reach(*body, params, options, seed);
}

ReachOutcome generate_reach(const ReachBody& body, const ReachParams& params,
                            const GenerateOptions& o, std::uint64_t seed) {
    ReachOutcome out;
    const Skeleton& s = body.skeleton;
    const Vec3 shoulder = body.standing_world.position_ws[kRightArm];
    const double reach = arm_reach_m(s);
    const double distance = (params.goal_ws - shoulder).norm();
    // Beyond the stretched arm plus what the trunk and pelvis can add, no
    // IK is tried: the shoulder can travel at most hip-to-shoulder plus the drop.
    const double max_reach =
        reach + (shoulder.y() - s.offset_ls[kHips].y()) + o.pelvis.drop_h * s.height_m;
    if (distance > max_reach) {
        out.result =
            reject(RejectReason::kUnreachable,
                   cat("goal ", distance, " m from the shoulder, beyond ", max_reach, " m"));
        return out;
    }
    StateConstraints constraints;
    constraints.clearance_margin_m = o.clearance_margin_m;
    const ActiveConfig comfort = comfort_config(body);
    IkTarget target{params.goal_ws, params.goal_rot.normalized(), 0};
    target.trunk_use =
        smoothstep((distance / reach - o.trunk_onset) / (o.trunk_full - o.trunk_onset));

    // Track the straight palm line; when the arm alone cannot get there, let
    // the whole trunk join and try again.
    StraightTrack track = track_straight_line(body, body.standing_config, target, comfort, o.ik,
                                              o.planner, constraints);
    if (!track.goal.converged && target.trunk_use < 1) {
        target.trunk_use = 1;
        track = track_straight_line(body, body.standing_config, target, comfort, o.ik, o.planner,
                                    constraints);
    }
    out.trunk_use = target.trunk_use;
    constexpr double kWorthRetryM = 0.02;  // a tracking that ends further off is out of reach
    if (!track.goal.converged && track.goal.position_error_m < kWorthRetryM) {
        // A fresh solve from standing can escape a local minimum of the tracking.
        const IkResult direct = solve_whole_body_ik(body, target, body.standing_config, comfort,
                                                    o.ik, 2 * o.ik.max_iterations);
        if (direct.converged) {
            track.goal = direct;
            track.all_valid = false;  // the tracked line does not end at this posture
        }
    }
    if (!track.goal.converged) {
        constexpr double kFarFromGoalM = 0.01;  // a stall this far off means out of reach
        const bool far = track.goal.position_error_m > kFarFromGoalM;
        out.result = reject(far ? RejectReason::kUnreachable : RejectReason::kIkNotConverged,
                            cat("IK ends ", track.goal.position_error_m * 1000, " mm and ",
                                rad_to_deg(track.goal.rotation_error_rad), " deg from the goal"));
        return out;
    }
    const ActiveConfig goal = track.goal.config;
    const StateCheck goal_check = check_state(body, goal, constraints);
    if (!goal_check.valid) {
        if (!goal_check.feet_planted ||
            goal_check.leg_limit_violation_rad > constraints.leg_limit_tolerance_rad)
            out.result = reject(RejectReason::kLegLimits,
                                cat("leg joint ", rad_to_deg(goal_check.leg_limit_violation_rad),
                                    " deg outside its range"));
        else if (goal_check.com_margin_m < constraints.min_com_margin_m)
            out.result =
                reject(RejectReason::kUnbalanced,
                       cat("COM ", -goal_check.com_margin_m * 1000, " mm outside the feet"));
        else
            out.result = reject(RejectReason::kGoalCollision,
                                cat("goal clearance ", goal_check.clearance_m * 1000, " mm"));
        return out;
    }

    // Config-space step between retiming samples: tracked waypoints are
    // already close together; planned paths have long segments whose palm
    // speed must be resolved finely for the bell to come out right.
    constexpr double kTrackedStep = 0.1, kPlannedStep = 0.02;
    TimedPath timed;
    if (track.all_valid) {
        track.configs.back() = goal;
        timed = densify(body, track.configs, kTrackedStep);
    } else {
        // Around the obstacle on the least curved palm path that stays clear;
        // its goal posture is the detour's own (valid, converged) solve. A
        // detour that has to bulge far is compared with RRT-Connect, whose
        // shortcut joint path sometimes finds a straighter way past (an
        // obstacle near one end needs a big symmetric bulge).
        auto detour =
            track_detour(body, body.standing_config, target, comfort, o.ik, o.planner, constraints);
        if (detour) {
            out.path_kind = PathKind::kDetour;
            detour->configs.back() = detour->goal.config;
            timed = densify(body, detour->configs, kTrackedStep);
        }
        constexpr double kCompareAbove = 1.05;  // straightness beyond which RRT is also tried
        if (!detour || palm_straightness(body, timed) > kCompareAbove) {
            const auto path =
                plan_joint_path(body, body.standing_config, goal, o.planner, constraints, seed);
            if (path.empty() && !detour) {
                out.result =
                    reject(RejectReason::kPlannerFailed,
                           cat("no path within ", o.planner.rrt_max_iterations, " RRT iterations"));
                return out;
            }
            if (!path.empty()) {
                TimedPath planned = densify(body, path, kPlannedStep);
                if (!detour || palm_straightness(body, planned) < palm_straightness(body, timed)) {
                    out.path_kind = PathKind::kPlanned;
                    timed = std::move(planned);
                }
            }
        }
    }

    // Minimum-jerk timing along the palm path, peak speed as requested.
    const double length = timed.arc_m.back();
    constexpr double kMinTravelM = 1e-4;  // shorter reaches take no time
    const double duration =
        std::max(min_jerk_duration_s(std::max(length, kMinTravelM), params.velocity_mps), 1.0 / o.fps);
    Motion m;
    m.source = MotionSource::kGroundTruth;
    m.params = params;
    m.duration_s = duration;
    m.fps = o.fps;
    auto pose_at = [&](double t) {
        return pack_pose(
            pose_body(body, config_at_arc(timed, length * min_jerk_fraction(t / duration))).pose);
    };
    m.keyframes.reserve(kKeyframeCount);
    for (int k = 0; k < kKeyframeCount; ++k)
        m.keyframes.push_back(pose_at(duration * k / kNetworkCount));
    const int frames = static_cast<int>(std::ceil(duration * o.fps - 1e-9)) + 1;
    m.frames.reserve(frames);
    for (int f = 0; f < frames; ++f) m.frames.push_back(pose_at(std::min(f / o.fps, duration)));

    auto metrics = measure_motion(body, m);
    if (!metrics.ok()) {
        out.result = reject(RejectReason::kFrameCheck, metrics.error().message);
        return out;
    }
    m.metrics = *metrics;
    constexpr double kFrameLimitToleranceRad = 1e-4;  // float storage of the pose vector
    constexpr double kFootSlideToleranceM = 1e-4;
    const MotionMetrics& q = m.metrics;
    std::string bad;
    if (q.min_clearance_m < o.clearance_margin_m)
        bad = cat("frame clearance ", q.min_clearance_m * 1000, " mm");
    else if (q.limit_violation_rad > kFrameLimitToleranceRad)
        bad = cat("frame limit violation ", rad_to_deg(q.limit_violation_rad), " deg");
    else if (q.max_foot_slide_m > kFootSlideToleranceM)
        bad = cat("foot slide ", q.max_foot_slide_m * 1000, " mm");
    else if (q.com_margin_m < 0)
        bad = cat("frame COM ", -q.com_margin_m * 1000, " mm outside the feet");
    else if (q.hand_position_error_m > o.position_tolerance_m ||
             q.hand_rotation_error_rad > o.rotation_tolerance_rad)
        bad = cat("final hand error ", q.hand_position_error_m * 1000, " mm, ",
                  rad_to_deg(q.hand_rotation_error_rad), " deg");
    if (bad.empty()) {
        const auto palm = palm_trajectory_ws(s, m);
        const SpeedProfile sp =
            palm.ok() ? measure_speed_profile(*palm, m.fps, m.duration_s, params.velocity_mps)
                      : SpeedProfile{0, 0, INFINITY};
        if (sp.max_deviation_fraction > o.max_speed_deviation)
            bad = cat("palm speed ", sp.max_deviation_fraction * 100,
                      " % of the peak off the minimum-jerk profile");
    }
    if (!bad.empty()) {
        out.result = reject(RejectReason::kFrameCheck, bad);
        return out;
    }
    out.result = std::move(m);
    return out;
}

}  // namespace reachdb
