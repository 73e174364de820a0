#include "core/generate/reach_generator.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/generate/lean_toward.hpp"
#include "core/generate/min_jerk.hpp"
#include "core/generate/motion_metrics.hpp"
#include "core/joint_limits.hpp"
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
    // The wrist at the middle of its ranges, where people keep it.
    const JointLimits& wrist = joint_limits(kRightHand);
    for (int i = 0; i < 2; ++i) c[kDofWrist + i] = 0.5 * (wrist.min_rad[i] + wrist.max_rad[i]);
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

// --- Goal posture --------------------------------------------------------

// Tracks the straight palm line; when the arm alone cannot get there, the
// whole trunk joins; a fresh solve from standing can escape a local minimum.
GoalPosture solve_goal_posture(const ReachBody& body, const ReachParams& params,
                               const GenerateOptions& o, const StateConstraints& constraints) {
    const Vec3 shoulder = body.standing_world.position_ws[kRightArm];
    const double reach = arm_reach_m(body.skeleton);
    const double distance = (params.goal_ws - shoulder).norm();
    const ActiveConfig comfort = comfort_config(body);
    GoalPosture g;
    g.target = IkTarget{params.goal_ws, params.goal_rot.normalized(), 0};
    g.target.trunk_use =
        smoothstep((distance / reach - o.trunk_onset) / (o.trunk_full - o.trunk_onset));
    g.track = track_straight_line(body, body.standing_config, g.target, comfort, o.ik, o.planner,
                                  constraints);
    if (!g.track.goal.converged && g.target.trunk_use < 1) {
        g.target.trunk_use = 1;
        g.track = track_straight_line(body, body.standing_config, g.target, comfort, o.ik,
                                      o.planner, constraints);
    }
    constexpr double kWorthRetryM = 0.02;  // a tracking that ends further off is out of reach
    if (!g.track.goal.converged && g.track.goal.position_error_m < kWorthRetryM) {
        const IkResult direct = solve_whole_body_ik(body, g.target, body.standing_config, comfort,
                                                    o.ik, 2 * o.ik.max_iterations);
        if (direct.converged) {
            g.track.goal = direct;
            g.track.all_valid = false;  // the tracked line does not end at this posture
        }
    }
    return g;
}

// Why a converged goal posture cannot be used, if it cannot.
std::optional<Rejected> check_goal_posture(const ReachBody& body, const ActiveConfig& goal,
                                           const StateConstraints& constraints,
                                           const GenerateOptions& o) {
    const StateCheck c = check_state(body, goal, constraints);
    if (!c.valid) {
        if (!c.feet_planted || c.leg_limit_violation_rad > constraints.leg_limit_tolerance_rad)
            return reject(
                RejectReason::kLegLimits,
                cat("leg joint ", rad_to_deg(c.leg_limit_violation_rad), " deg outside its range"));
        if (c.com_margin_m < constraints.min_com_margin_m)
            return reject(RejectReason::kUnbalanced,
                          cat("COM ", -c.com_margin_m * 1000, " mm outside the feet"));
        return reject(RejectReason::kGoalCollision,
                      cat("goal clearance ", c.clearance_m * 1000, " mm"));
    }
    // Elevation of the clavicle is its second angle, negative up.
    const double shrug = -goal[kDofClavicle + 1];
    if (shrug > o.max_shrug_rad)
        return reject(RejectReason::kUnnatural,
                      cat("shoulder shrugged ", rad_to_deg(shrug), " deg, more than ",
                          rad_to_deg(o.max_shrug_rad)));
    const BodyState st = pose_body(body, goal);
    const Quat chest = st.world.rotation_ws[kSpine2];
    const Vec3 elbow_cs =
        chest.conjugate() * (st.world.position_ws[kRightForeArm] - st.world.position_ws[kSpine2]);
    const double h = body.skeleton.height_m;
    if (elbow_cs.z() < -o.max_elbow_behind_h * h)
        return reject(RejectReason::kUnnatural,
                      cat("elbow ", -elbow_cs.z() * 1000, " mm behind the chest"));
    const JointLimits& wrist = joint_limits(kRightHand);
    for (int i = 0; i < 2; ++i) {
        const double a = goal[kDofWrist + i];
        const double margin = o.wrist_margin * (wrist.max_rad[i] - wrist.min_rad[i]);
        if (a < wrist.min_rad[i] + margin || a > wrist.max_rad[i] - margin)
            return reject(RejectReason::kUnnatural,
                          cat("wrist angle ", rad_to_deg(a), " deg at the end of its range"));
    }
    return std::nullopt;
}

// --- Path choice ---------------------------------------------------------

struct ChosenPath {
    TimedPath timed;
    PathKind kind = PathKind::kStraight;
};

// The straight line when it stays clear; around the obstacle on the least
// curved palm path that does, compared with RRT-Connect when the detour has
// to bulge far (an obstacle near one end needs a big symmetric bulge).
std::optional<ChosenPath> choose_path(const ReachBody& body, GoalPosture& g,
                                      const GenerateOptions& o, const StateConstraints& constraints,
                                      std::uint64_t seed) {
    // Config-space step between retiming samples: tracked waypoints are
    // already close together; planned paths have long segments whose palm
    // speed must be resolved finely for the bell to come out right.
    constexpr double kTrackedStep = 0.1, kPlannedStep = 0.02;
    const ActiveConfig goal = g.track.goal.config;
    ChosenPath c;
    if (g.track.all_valid) {
        g.track.configs.back() = goal;
        c.timed = densify(body, g.track.configs, kTrackedStep);
        return c;
    }
    auto detour = track_detour(body, body.standing_config, g.target, comfort_config(body), o.ik,
                               o.planner, constraints);
    if (detour) {
        c.kind = PathKind::kDetour;
        detour->configs.back() = detour->goal.config;
        c.timed = densify(body, detour->configs, kTrackedStep);
    }
    constexpr double kCompareAbove = 1.05;  // straightness beyond which RRT is also tried
    if (detour && palm_straightness(body, c.timed) <= kCompareAbove) return c;
    const auto path =
        plan_joint_path(body, body.standing_config, goal, o.planner, constraints, seed);
    if (path.empty()) return detour ? std::optional<ChosenPath>(c) : std::nullopt;
    TimedPath planned = densify(body, path, kPlannedStep);
    if (!detour || palm_straightness(body, planned) < palm_straightness(body, c.timed)) {
        c.kind = PathKind::kPlanned;
        c.timed = std::move(planned);
    }
    return c;
}

// --- Retiming ------------------------------------------------------------

// The reaching body at clip time t: the palm where its minimum-jerk travel
// has it, the trunk (pelvis and spine) ahead, at its own later phase, and
// the arm solved onto the palm target (arm-only IK). Empty when the arm
// cannot keep the palm on its path with the trunk ahead.
class ReachingBody {
  public:
    ReachingBody(const ReachBody& body, const TimedPath& path, const ReachTiming& timing,
                 const IkOptions& ik)
        : body_(body), path_(path), timing_(timing), arm_ik_(ik) {
        arm_ik_.min_trunk_use = 0;  // trunk weights 0: only the arm moves
    }

    std::optional<ActiveConfig> config_at(double t, bool trunk_ahead) const {
        const double length = path_.arc_m.back();
        const double hand = timing_.hand_phase(t), trunk = timing_.trunk_phase(t);
        ActiveConfig q = config_at_arc(path_, length * min_jerk_fraction(hand));
        if (!trunk_ahead || trunk <= hand || hand <= 0 || hand >= 1) return q;
        const ActiveConfig ahead = config_at_arc(path_, length * min_jerk_fraction(trunk));
        const WorldPose w = pose_body(body_, q).world;
        const IkTarget target{palm_position_ws(body_.skeleton, w), palm_rotation_ws(w), 0};
        ActiveConfig seed = q;
        seed.head<kDofClavicle>() = ahead.head<kDofClavicle>();
        const IkResult r = solve_whole_body_ik(body_, target, seed, q, arm_ik_);
        if (!r.converged) return std::nullopt;
        return r.config;
    }

  private:
    const ReachBody& body_;
    const TimedPath& path_;
    ReachTiming timing_;
    IkOptions arm_ik_;
};

// Keyframes and dense frames of the whole clip; empty when a frame's arm
// cannot follow the trunk ahead.
std::optional<Motion> retime(const ReachingBody& reaching, const ReachBody& body,
                             const ReachParams& params, const ReachTiming& timing,
                             const BodyLanguage& language, double fps, bool trunk_ahead) {
    Motion m;
    m.source = MotionSource::kGroundTruth;
    m.params = params;
    m.duration_s = timing.duration_s();
    m.fps = fps;
    auto pose_at = [&](double t) -> std::optional<PoseVector> {
        const auto q = reaching.config_at(t, trunk_ahead);
        if (!q) return std::nullopt;
        return pack_pose(language.apply(pose_body(body, *q).pose, t));
    };
    m.keyframes.reserve(kKeyframeCount);
    for (int k = 0; k < kKeyframeCount; ++k) {
        auto v = pose_at(m.duration_s * k / kNetworkCount);
        if (!v) return std::nullopt;
        m.keyframes.push_back(*v);
    }
    const int frames = static_cast<int>(std::ceil(m.duration_s * fps - 1e-9)) + 1;
    m.frames.reserve(frames);
    for (int f = 0; f < frames; ++f) {
        auto v = pose_at(std::min(f / fps, m.duration_s));
        if (!v) return std::nullopt;
        m.frames.push_back(*v);
    }
    return m;
}

// --- Acceptance ----------------------------------------------------------

// Measures the motion and says what it breaks, if anything.
std::optional<Rejected> accept(const ReachBody& body, Motion& m, const ReachTiming& timing,
                               const GenerateOptions& o) {
    auto metrics = measure_motion(body, m);
    if (!metrics.ok()) return reject(RejectReason::kFrameCheck, metrics.error().message);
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
        const auto palm = palm_trajectory_ws(body.skeleton, m);
        double length = 0;
        if (palm.ok())
            for (std::size_t i = 1; i < palm->size(); ++i)
                length += ((*palm)[i] - (*palm)[i - 1]).norm();
        const double peak = timing.peak_speed_mps(length);
        const SpeedProfile sp =
            palm.ok() && peak > 0
                ? measure_speed_profile(*palm, m.fps, timing.lead_s, timing.hand_s, peak)
                : SpeedProfile{0, 0, palm.ok() ? 0.0 : INFINITY};
        if (sp.max_deviation_fraction > o.max_speed_deviation)
            bad = cat("palm speed ", sp.max_deviation_fraction * 100,
                      " % of the peak off the minimum-jerk profile");
    }
    if (bad.empty()) return std::nullopt;
    return reject(RejectReason::kFrameCheck, bad);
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
        case RejectReason::kUnnatural:
            return "unnatural-posture";
    }
    return "";
}

Status GenerateOptions::validate() const {
    if (!(fps >= 1 && fps <= kMaxFps))
        return Error{cat("fps ", fps, " is out of range: valid is 1 to ", kMaxFps)};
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
    if (!std::isfinite(max_shrug_rad) || max_shrug_rad < 0 || !std::isfinite(max_elbow_behind_h) ||
        !std::isfinite(wrist_margin) || wrist_margin < 0 || wrist_margin >= 0.5)
        return Error{cat("posture bounds (shrug ", rad_to_deg(max_shrug_rad), " deg, elbow ",
                         max_elbow_behind_h, " H, wrist margin ", wrist_margin,
                         ") are invalid: valid are shrug >= 0 and a wrist margin in [0, 0.5)")};
    REACHDB_TRY(ik.validate());
    REACHDB_TRY(planner.validate());
    REACHDB_TRY(pelvis.validate());
    REACHDB_TRY(timing.validate());
    REACHDB_TRY(body_language.validate());
    return {};
}

double arm_reach_m(const Skeleton& s) {
    return s.offset_ls[kRightForeArm].norm() + s.offset_ls[kRightHand].norm() +
           s.end_site_ls[kRightHand].norm();
}

GoalPosture solve_natural_goal_posture(const ReachBody& standing_body, const ReachParams& params,
                                       const GenerateOptions& o,
                                       const StateConstraints& constraints) {
    GoalPosture g;
    for (int level = 0; level < kLeanLevels; ++level) {
        ReachBody body = lean_level(standing_body, params.goal_ws, level, o.max_shrug_rad);
        g = solve_goal_posture(body, params, o, constraints);
        g.body = std::move(body);
        if (ends_lean_search(g.body, level, g.track.goal.converged, g.track.goal.config,
                             params.goal_ws))
            break;
    }
    return g;
}

Result<ReachOutcome> generate_reach(const ReachParams& params, const GenerateOptions& options,
                                    std::uint64_t seed) {
    REACHDB_TRY(params.validate());
    REACHDB_TRY(options.validate());
    REACHDB_ASSIGN_OR_RETURN(const ReachBody body,
                             make_reach_body(params.height_m, options.pelvis));
    return generate_reach(body, params, options, seed);
}

ReachOutcome generate_reach(const ReachBody& standing_body, const ReachParams& params,
                            const GenerateOptions& o, std::uint64_t seed) {
    ReachOutcome out;
    const Skeleton& s = standing_body.skeleton;
    const Vec3 shoulder = standing_body.standing_world.position_ws[kRightArm];
    const double distance = (params.goal_ws - shoulder).norm();
    // Beyond the stretched arm plus what the trunk and pelvis can add, no
    // IK is tried: the shoulder can travel at most hip-to-shoulder plus the drop.
    const double max_reach =
        arm_reach_m(s) + (shoulder.y() - s.offset_ls[kHips].y()) + o.pelvis.drop_h * s.height_m;
    if (distance > max_reach) {
        out.result =
            reject(RejectReason::kUnreachable,
                   cat("goal ", distance, " m from the shoulder, beyond ", max_reach, " m"));
        return out;
    }
    StateConstraints constraints;
    constraints.clearance_margin_m = o.clearance_margin_m;

    GoalPosture g = solve_natural_goal_posture(standing_body, params, o, constraints);
    const ReachBody* body = &g.body;
    out.trunk_use = g.target.trunk_use;
    if (!g.track.goal.converged) {
        constexpr double kFarFromGoalM = 0.01;  // a stall this far off means out of reach
        const bool far = g.track.goal.position_error_m > kFarFromGoalM;
        out.result = reject(far ? RejectReason::kUnreachable : RejectReason::kIkNotConverged,
                            cat("IK ends ", g.track.goal.position_error_m * 1000, " mm and ",
                                rad_to_deg(g.track.goal.rotation_error_rad), " deg from the goal"));
        return out;
    }
    if (auto bad = check_goal_posture(*body, g.track.goal.config, constraints, o)) {
        out.result = std::move(*bad);
        return out;
    }
    const auto path = choose_path(*body, g, o, constraints, seed);
    if (!path) {
        out.result =
            reject(RejectReason::kPlannerFailed,
                   cat("no path within ", o.planner.rrt_max_iterations, " RRT iterations"));
        return out;
    }
    out.path_kind = path->kind;

    constexpr double kMinTravelM = 1e-4;  // shorter reaches take no time
    const ReachTiming timing =
        plan_reach_timing(std::max(path->timed.arc_m.back(), kMinTravelM), params.velocity_mps,
                          o.body_language.gaze_lead_s, o.timing);
    out.timing = timing;
    const ReachingBody reaching(*body, path->timed, timing, o.ik);
    BodyLanguage language = plan_body_language(body->skeleton, body->standing_world,
                                               pose_body(*body, g.track.goal.config).world,
                                               params.goal_ws, timing, o.body_language);
    // The trunk ahead of the hand and the free arm hanging where they can; a
    // free arm that would touch the body swings away from the goal instead,
    // further on each retry; the trunk falls back to the hand's own phase
    // where the arm cannot keep up.
    Rejected last = reject(RejectReason::kFrameCheck, "no frames");
    for (bool trunk_ahead : {true, false}) {
        language.free_arm.counter_swing = 0;
        for (int attempt = 0;; ++attempt) {
            auto m = retime(reaching, *body, params, timing, language, o.fps, trunk_ahead);
            if (!m) break;
            auto bad = accept(*body, *m, timing, o);
            if (!bad) {
                out.result = std::move(*m);
                return out;
            }
            last = std::move(*bad);
            const bool clearance = m->metrics.min_clearance_m < o.clearance_margin_m;
            if (!clearance || attempt >= int(std::size(kCounterSwingSteps))) break;
            language.free_arm.counter_swing = kCounterSwingSteps[attempt];
        }
    }
    out.result = std::move(last);
    return out;
}

}  // namespace reachdb
