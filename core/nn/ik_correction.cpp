#include "core/nn/ik_correction.hpp"

#include <algorithm>
#include <optional>

#include "core/generate/body_language.hpp"
#include "core/generate/clearance.hpp"
#include "core/generate/lean_toward.hpp"
#include "core/generate/reach_generator.hpp"
#include "core/generate/skeleton_body.hpp"
#include "core/joint_limits.hpp"
#include "core/limit_projection.hpp"

namespace reachdb::nn {

namespace {
// Joints the IK's pose_body decides: the pelvis, spine and right arm (the
// active groups) and both legs. The left arm, neck and head keep the network's pose.
constexpr int kFirstLegJoint = kLeftUpLeg;  // legs are kLeftUpLeg .. kRightToeBase

// A planted leg joint beyond its range by more than this moves the pelvis
// toward standing: above float rounding of the pose vector (~1e-6 rad),
// far below the 0.1 degree (1.7e-3 rad) reachdb eval counts as a violation.
constexpr double kLegLimitToleranceRad = 1e-4;
constexpr int kLegRepairBisections = 10;  // the pelvis share found to 1/1024
// The pelvis DOFs of an ActiveConfig: translation then Hips rotation, before the spine.
constexpr int kPelvisDofs = kDofSpine;

// The generator's defaults: its self-collision margin, shrug bound and body language.
const GenerateOptions kGenerator;
const double kClearanceMarginM = kGenerator.clearance_margin_m;
// The left arm is not an IK DOF: frames where it comes nearer than the
// margin to the body are lifted sideways (shoulder abduction, +Z of the
// arm's parent frame) until it is this far, a millimetre past the IK's own
// clearance target.
constexpr int kLeftArmJoints[] = {kLeftArm, kLeftForeArm, kLeftHand};
constexpr double kMaxAbductionRad = deg_to_rad(40);  // a relaxed arm held away, not a raise
constexpr int kAbductionBisections = 8;              // 40 deg / 256 = 0.16 deg
constexpr double kAboveTargetM = 0.001;
// The push-apart IK starts on its hand target: a few steps separate a pair
// (0.2 rad per step at most); it stops on its stall rule when it cannot.
constexpr int kPushIterations = 24;
// At the last frame a push-apart is kept only if the palm stays this near
// the goal: the end correction's own tolerance is 0.2 mm and 0.1 degree.
constexpr double kEndPalmToleranceM = 0.0005;
constexpr double kEndHandToleranceRad = deg_to_rad(0.2);
// Corrections fade in and out over this time either side of the frames
// that need them, on the minimum-jerk profile: about a third of the
// shortest reaches, long enough that no frame-to-frame step stands out.
constexpr double kFadeS = 0.15;
constexpr int kMinFadeFrames = 2;
// An end solve this far off the goal has stalled (the generator accepts a
// motion within 1 mm and 0.5 deg): the generator's own goal posture is tried.
constexpr double kStalledM = 0.001;
constexpr double kStalledRad = deg_to_rad(0.5);
// A frame time this near a phase boundary counts as on it (float rounding).
constexpr double kSameFrameTolerance = 1e-9;

// The planted legs' soft zone: the generator's (kKneeSlackM, core/postures.hpp),
// of which the soft-kneed standing start is the fixed point, so the first
// frames do not dip and the knees never lock straight.
constexpr double kLegSoftZoneM = kKneeSlackM;

Result<std::vector<Pose>> unpack_frames(const std::vector<PoseVector>& frames) {
    std::vector<Pose> poses(frames.size());
    for (std::size_t f = 0; f < frames.size(); ++f) {
        REACHDB_ASSIGN_OR_RETURN(auto p, unpack_pose(frames[f]));
        poses[f] = p;
    }
    return poses;
}

void copy_legs(const Pose& from, Pose& to) {
    to.root_ws = from.root_ws;
    to.local[kHips] = from.local[kHips];
    for (int j = kFirstLegJoint; j < kJointCount; ++j) to.local[j] = from.local[j];
}

// The pelvis (translation and rotation) moved toward standing just far
// enough that both planted legs are within their ranges (standing is).
ActiveConfig legs_in_range(const ReachBody& body, ActiveConfig q,
                           double soft_zone_m = kLegSoftZoneM) {
    auto fits = [&](const ActiveConfig& c) {
        return leg_limit_violation_rad(body, c, soft_zone_m) <= kLegLimitToleranceRad;
    };
    if (fits(q)) return q;
    ActiveConfig standing_pelvis = q;
    standing_pelvis.head<kPelvisDofs>() = body.standing_config.head<kPelvisDofs>();
    if (!fits(standing_pelvis)) return q;
    double lo = 0, hi = 1;
    for (int i = 0; i < kLegRepairBisections; ++i) {
        const double mid = 0.5 * (lo + hi);
        ActiveConfig c = q;
        c.head<kPelvisDofs>() +=
            mid * (standing_pelvis.head<kPelvisDofs>() - q.head<kPelvisDofs>());
        (fits(c) ? hi : lo) = mid;
    }
    q.head<kPelvisDofs>() += hi * (standing_pelvis.head<kPelvisDofs>() - q.head<kPelvisDofs>());
    return q;
}

// How a frame's correction mixes those of two frames that have one:
// lerp(value(from), value(to), w), a -1 side meaning no correction.
struct Mix {
    int from = -1, to = -1;
    double w = 0;
};

// Corrections known at some frames (`known`; frame 0, the start, always
// with none) spread to the others: between known frames at most two fades
// apart interpolated on the minimum-jerk profile, elsewhere faded to none
// over `fade` frames either side (two known frames farther apart than two
// fades never both reach a frame).
std::vector<Mix> spread_corrections(const std::vector<char>& known, int fade) {
    const int n = int(known.size());
    std::vector<Mix> mix{std::size_t(n)};
    std::vector<int> left(std::size_t(n), -1), right(std::size_t(n), -1);
    for (int f = 0, last = -1; f < n; ++f) {
        if (known[std::size_t(f)]) last = f;
        left[std::size_t(f)] = last;
    }
    for (int f = n - 1, next = -1; f >= 0; --f) {
        if (known[std::size_t(f)]) next = f;
        right[std::size_t(f)] = next;
    }
    for (int f = 0; f < n; ++f) {
        Mix& m = mix[std::size_t(f)];
        const int l = left[std::size_t(f)], r = right[std::size_t(f)];
        if (known[std::size_t(f)]) {
            m = {f, f, 0};
        } else if (l >= 0 && r >= 0 && r - l <= 2 * fade) {
            m = {l, r, min_jerk_weight(double(f - l) / double(r - l))};
        } else if (l >= 0 && f - l < fade) {
            m = {l, -1, min_jerk_weight(double(f - l) / fade)};
        } else if (r >= 0 && r - f < fade) {
            m = {-1, r, min_jerk_weight(1.0 - double(r - f) / fade)};
        }
    }
    return mix;
}

// A change of a frame: root translation and each joint's local rotation
// turned by a rotation in its parent's frame (new = turn * old).
struct Correction {
    Vec3 root_m = Vec3::Zero();
    std::array<Quat, kJointCount> turn;
    Correction() { turn.fill(Quat::Identity()); }
};

Correction mixed(const std::vector<Correction>& at, const Mix& m) {
    const Correction none;
    const Correction& a = m.from >= 0 ? at[std::size_t(m.from)] : none;
    const Correction& b = m.to >= 0 ? at[std::size_t(m.to)] : none;
    Correction c;
    c.root_m = a.root_m + m.w * (b.root_m - a.root_m);
    for (int j = 0; j < kJointCount; ++j)
        c.turn[std::size_t(j)] = a.turn[std::size_t(j)].slerp(m.w, b.turn[std::size_t(j)]);
    return c;
}

bool is_none(const Mix& m) { return m.from < 0 && m.to < 0; }

Pose corrected(const Pose& p, const Correction& c) {
    Pose out = p;
    out.root_ws += c.root_m;
    for (int j = 0; j < kJointCount; ++j)
        out.local[j] = canonical((c.turn[std::size_t(j)] * p.local[j]).normalized());
    return out;
}

// Shoulder abduction of the left arm as a turn in its parent's frame: about
// +Z, which takes the hanging arm (-Y) out to the left (+X). A turn, not an
// Euler angle: the hanging arm is near its Euler order's gimbal lock.
Quat abduction(double lift_rad) { return axis_rotation(2, lift_rad); }

class IkCorrector final : public MotionCorrector {
  public:
    IkCorrector(ReachBody body, const ReachParams& params, const IkOptions& options)
        : body_(std::move(body)), params_(params), options_(options) {
        options_.leg_soft_zone_m = kLegSoftZoneM;  // the last frame's legs
        target_.palm_ws = params.goal_ws;
        target_.hand_ws = params.goal_rot;
        target_.trunk_use = 1.0;  // the end correction may use the whole body
        push_options_ = options;
        push_options_.require_clearance = true;
    }

    Result<Pose> correct_end(const Pose& end_pose) override {
        // In the generator's trunk bounds (lean_level): the first solve that
        // converges without leaning away is kept, else the best.
        std::optional<IkResult> kept;
        for (int level = 0; level < kLeanLevels; ++level) {
            const ReachBody b = lean_level(body_, target_.palm_ws, level, kGenerator.max_shrug_rad);
            const IkResult r = solve_end(b, end_pose);
            if (ends_lean_search(b, level, r.converged, r.config, target_.palm_ws)) {
                kept = r;
                break;
            }
            if (!kept || (r.converged && !kept->converged) ||
                (r.converged == kept->converged && r.position_error_m < kept->position_error_m))
                kept = r;
        }
        if (kept->position_error_m > kStalledM || kept->rotation_error_rad > kStalledRad) {
            // Goals the network's pose and standing both stall short of (far
            // to the side behind the shoulder, overhead behind the head): the
            // generator's own goal posture, tracked along the straight palm
            // line from standing, kept when it ends nearer.
            const GoalPosture g = solve_natural_goal_posture(body_, params_, kGenerator, {});
            if (g.track.goal.position_error_m < kept->position_error_m) kept = g.track.goal;
        }
        const IkResult& r = *kept;
        const BodyState st = pose_body(body_, r.config, kLegSoftZoneM);
        Pose out = end_pose;
        copy_legs(st.pose, out);
        for (const DofGroup& g : kRotationGroups)
            for (int k = 0; k < g.joint_count; ++k)
                out.local[g.joints[k]] = st.pose.local[g.joints[k]];
        // The pelvis before planting: plant_feet plants the last frame with
        // the same soft legs, which puts it, and the palm, where the IK had them.
        out.root_ws = body_.standing.root_ws + r.config.segment<3>(kDofRoot);
        return out;
    }

    Status plant_feet(std::vector<PoseVector>& frames, double /*fps*/) override {
        pelvis_shift_m_.assign(frames.size(), Vec3::Zero());
        for (std::size_t f = 1; f < frames.size(); ++f) {
            REACHDB_ASSIGN_OR_RETURN(auto pose, unpack_pose(frames[f]));
            const Pose p = planted(pose, kLegSoftZoneM);
            pelvis_shift_m_[f] = pose.root_ws - p.root_ws;
            frames[f] = pack_pose(p);
        }
        return {};
    }

    Status push_apart(std::vector<PoseVector>& frames, double fps,
                      const ReachTiming& timing) override {
        const std::size_t n = frames.size();
        if (n < 2) return {};
        // The settle: the frames at rest on the goal, from the hand's arrival.
        const auto arrival = std::size_t(
            std::max(1.0, std::ceil((timing.lead_s + timing.hand_s) * fps - kSameFrameTolerance)));
        const std::size_t settle = std::min(arrival, n - 1);
        REACHDB_ASSIGN_OR_RETURN(std::vector<Pose> poses, unpack_frames(frames));
        // Most motions have no frame below the margin: one clearance per frame.
        std::vector<char> low(n, 0);
        bool any = false;
        for (std::size_t f = 1; f < n; ++f) {
            const WorldPose w = forward_kinematics(body_.skeleton, poses[f]);
            low[f] = fast_min_clearance(body_.capsules, capsules_ws(body_.capsules, w)).distance_m <
                     kClearanceMarginM;
            any = any || low[f];
        }
        if (!any) return {};
        const int fade = std::max(kMinFadeFrames, int(std::lround(kFadeS * fps)));
        std::vector<char> changed(n, 0);
        lift_left_arm(poses, fade, low, changed);
        // A solve that separates one pair can bring another near (the hand
        // to the thigh as the arm leaves the hip): a second pass takes it,
        // looking only at the frames the first one changed.
        std::vector<char> check = low;
        for (std::size_t f = 1; f < n; ++f) check[f] = check[f] || changed[f];
        constexpr int kIkPasses = 2;
        for (int pass = 0; pass < kIkPasses; ++pass) {
            std::vector<char> moved(n, 0);
            if (!separate_with_ik(poses, fade, settle, check, moved)) break;
            for (std::size_t f = 1; f < n; ++f) changed[f] = changed[f] || moved[f];
            check = moved;
        }
        for (std::size_t f = 1; f < n; ++f) {
            if (!changed[f]) continue;
            project_to_limits(poses[f]);
            frames[f] = pack_pose(planted(unplanted(poses[f], f), kLegSoftZoneM));
        }
        return {};
    }

    Status set_body_language(std::vector<PoseVector>& frames, double fps,
                             const ReachTiming& timing) override {
        const std::size_t n = frames.size();
        if (n < 2) return {};
        REACHDB_ASSIGN_OR_RETURN(std::vector<Pose> reaching, unpack_frames(frames));
        // The eyes of the end posture with the head as at standing relative
        // to the chest, as the generator plans from its goal posture.
        Pose end = reaching.back();
        end.local[kNeck] = body_.standing.local[kNeck];
        end.local[kHead] = body_.standing.local[kHead];
        BodyLanguage language = plan_body_language(
            body_.skeleton, body_.standing_world, forward_kinematics(body_.skeleton, end),
            target_.palm_ws, timing, kGenerator.body_language);
        // The free arm hangs where it can; where hanging would touch the body
        // it swings away from the goal, further on each try (the generator's
        // steps); what still touches is push_apart's.
        std::vector<Pose> set(n);
        for (std::size_t attempt = 0;; ++attempt) {
            const bool last_try = attempt >= std::size(kCounterSwingSteps);
            bool clear = true;
            for (std::size_t f = 1; f < n && (clear || last_try); ++f) {
                set[f] = language.apply(reaching[f], double(f) / fps);
                clear = clear && left_arm_clearance_m(set[f]) >= kClearanceMarginM;
            }
            if (clear || last_try) break;
            language.free_arm.counter_swing = kCounterSwingSteps[attempt];
        }
        for (std::size_t f = 1; f < n; ++f) frames[f] = pack_pose(set[f]);
        return {};
    }

  private:
    // The end pose solved onto the goal within `b`'s bounds, seeded from the
    // network's pose (also the null-space rest posture: the IK moves only as
    // far from it as the goal requires). The network's end pose can lie in
    // another basin than the goal's (goals against the body or behind its
    // plane): a fresh solve from standing, as the generator retries, is kept
    // when it ends nearer.
    IkResult solve_end(const ReachBody& b, const Pose& end_pose) const {
        const ActiveConfig seed =
            legs_in_range(b, config_from_pose(b, end_pose, true), kLegSoftZoneM);
        IkResult r = solve_whole_body_ik(b, target_, seed, seed, options_);
        if (r.converged) return r;
        const IkResult fresh = solve_whole_body_ik(b, target_, b.standing_config, seed, options_,
                                                   2 * options_.max_iterations);
        return fresh.position_error_m < r.position_error_m ? fresh : r;
    }

    // A planted frame with the pelvis where plant_feet found it. Soft planting
    // lowers a pelvis it is given anew (it is not idempotent, as hard
    // planting is), so what push_apart changes is re-planted, and seeds its
    // IK, from the unplanted pelvis plus the change.
    Pose unplanted(const Pose& frame, std::size_t f) const {
        Pose p = frame;
        if (f < pelvis_shift_m_.size()) p.root_ws += pelvis_shift_m_[f];
        return p;
    }

    // A frame with its legs planted, softly by soft_zone_m.
    Pose planted(const Pose& frame, double soft_zone_m) const {
        // Most frames: the frame's own pelvis, planted legs in range.
        Pose out = frame;
        if (plant_legs(body_, out, soft_zone_m) &&
            leg_limit_excess_rad(out) <= kLegLimitToleranceRad)
            return out;
        const ActiveConfig q =
            legs_in_range(body_, config_from_pose(body_, frame, false), soft_zone_m);
        out = frame;
        copy_legs(pose_body(body_, q, soft_zone_m).pose, out);
        return out;
    }

    double left_arm_clearance_m(const Pose& p) const {
        return min_clearance_involving(body_.capsules, forward_kinematics(body_.skeleton, p),
                                       kLeftArmJoints)
            .distance_m;
    }

    // The smallest abduction that takes the left arm clear, kMaxAbductionRad at most.
    double abduction_needed_rad(const Pose& p) const {
        const double want_m = options_.clearance_target_m + kAboveTargetM;
        double lo = 0, hi = kMaxAbductionRad;
        Pose trial = p;
        for (int i = 0; i < kAbductionBisections; ++i) {
            const double mid = 0.5 * (lo + hi);
            trial.local[kLeftArm] = abduction(mid) * p.local[kLeftArm];
            (left_arm_clearance_m(trial) >= want_m ? hi : lo) = mid;
        }
        return hi;
    }

    // Frames to look at: `check`; frames changed: set in `changed`.
    void lift_left_arm(std::vector<Pose>& poses, int fade, const std::vector<char>& check,
                       std::vector<char>& changed) const {
        const std::size_t n = poses.size();
        std::vector<double> lift(n, 0.0);
        std::vector<char> known(n, 0);
        known[0] = 1;
        bool any = false;
        for (std::size_t f = 1; f < n; ++f) {
            if (!check[f] || left_arm_clearance_m(poses[f]) >= kClearanceMarginM) continue;
            lift[f] = abduction_needed_rad(poses[f]);
            known[f] = 1;
            any = true;
        }
        if (!any) return;
        const std::vector<Mix> mix = spread_corrections(known, fade);
        for (std::size_t f = 1; f < n; ++f) {
            const Mix& m = mix[f];
            if (is_none(m)) continue;
            const double a = m.from >= 0 ? lift[std::size_t(m.from)] : 0.0;
            const double b = m.to >= 0 ? lift[std::size_t(m.to)] : 0.0;
            poses[f].local[kLeftArm] =
                canonical((abduction(a + m.w * (b - a)) * poses[f].local[kLeftArm]).normalized());
            changed[f] = 1;
        }
    }

    // Frames still below the margin: the whole-body IK with its collision
    // rows, holding the frame's own palm position and hand rotation, seeded
    // from the frame; the change spread over the neighbours as turns of the
    // joints, exact at the solved frames.
    // Returns whether any frame needed it.
    bool separate_with_ik(std::vector<Pose>& poses, int fade, std::size_t settle,
                          const std::vector<char>& check, std::vector<char>& changed) const {
        const std::size_t n = poses.size();
        std::vector<Correction> at(n);
        std::vector<char> known(n, 0);
        known[0] = 1;
        // The settle (frames settle .. n - 1, at rest on the goal) takes the
        // last frame's correction, and none unless it keeps the palm on the
        // goal: pushed apart one by one, its frames left the goal and the
        // last one snapped back.
        for (std::size_t f = settle; f < n; ++f) known[f] = 1;
        bool any = false;
        ActiveConfig carried = ActiveConfig::Zero();
        for (std::size_t f = 1; f < n; ++f) {
            if (!check[f] || (f >= settle && f + 1 < n)) continue;
            const WorldPose w = forward_kinematics(body_.skeleton, poses[f]);
            const CapsulesWs ws = capsules_ws(body_.capsules, w);
            const Clearance c = fast_min_clearance(body_.capsules, ws);
            if (c.distance_m >= kClearanceMarginM) continue;
            IkTarget t;
            t.palm_ws = palm_position_ws(body_.skeleton, w) + hand_way_out(ws, c, f + 1 == n);
            t.hand_ws = palm_rotation_ws(w);
            t.trunk_use = 1.0;
            // Seeded with the previous frame's change when it had one: solved
            // from its own pose alone, each frame may land on another of the
            // many separating configurations, and the motion would flicker.
            const ActiveConfig own = config_from_pose(body_, unplanted(poses[f], f), false);
            const ActiveConfig seed = known[f - 1] && f > 1 ? ActiveConfig(own + carried) : own;
            IkOptions options = push_options_;
            options.leg_soft_zone_m = kLegSoftZoneM;
            const IkResult r = solve_whole_body_ik(body_, t, seed, seed, options, kPushIterations);
            carried = r.config - own;
            if (f + 1 == n && (r.position_error_m > kEndPalmToleranceM ||
                               r.rotation_error_rad > kEndHandToleranceRad))
                continue;  // the goal comes first
            const Pose solved = pose_body(body_, r.config, options.leg_soft_zone_m).pose;
            Correction& k = at[f];
            k.root_m = solved.root_ws - poses[f].root_ws;
            for (const DofGroup& g : kRotationGroups)
                for (int i = 0; i < g.joint_count; ++i) {
                    const int j = g.joints[std::size_t(i)];
                    k.turn[std::size_t(j)] = solved.local[j] * poses[f].local[j].conjugate();
                }
            known[f] = 1;
            any = true;
        }
        for (std::size_t f = settle; f + 1 < n; ++f) at[f] = at[n - 1];
        if (!any) return false;
        const std::vector<Mix> mix = spread_corrections(known, fade);
        for (std::size_t f = 1; f < n; ++f) {
            if (is_none(mix[f])) continue;
            poses[f] = corrected(poses[f], mixed(at, mix[f]));
            changed[f] = 1;
        }
        return true;
    }

    // Held in place, a hand or forearm touching the body (the thigh, in low
    // reaches) cannot leave it: before the last frame its target moves out along the
    // pair's separation by the missing clearance. The last frame's palm
    // stays on the goal.
    Vec3 hand_way_out(const CapsulesWs& ws, const Clearance& c, bool last_frame) const {
        const auto& caps = body_.capsules.capsules;
        const int a = c.capsule_a, b = c.capsule_b;
        auto carries_palm = [&](int capsule) {
            return caps[capsule].joint == kRightHand || caps[capsule].joint == kRightForeArm;
        };
        if (last_frame || a < 0 || (!carries_palm(a) && !carries_palm(b))) return Vec3::Zero();
        const int hand = carries_palm(a) ? a : b, other = hand == a ? b : a;
        const auto [on_hand, on_other] =
            segment_closest_points(ws.a[hand], ws.b[hand], ws.a[other], ws.b[other]);
        const Vec3 sep = on_hand - on_other;
        constexpr double kCoincidentM = 1e-9;  // axes touching: no separation direction
        if (sep.norm() < kCoincidentM) return Vec3::Zero();
        return sep.normalized() * (options_.clearance_target_m - c.distance_m);
    }

    ReachBody body_;
    ReachParams params_;
    IkOptions options_, push_options_;
    IkTarget target_;
    std::vector<Vec3> pelvis_shift_m_;  // per frame: unplanted minus planted root, plant_feet's
};
}  // namespace

ActiveConfig config_from_pose(const ReachBody& body, const Pose& pose, bool clamp) {
    ActiveConfig q = body.standing_config;
    q.segment<3>(kDofRoot) = pose.root_ws - body.standing.root_ws;
    for (const DofGroup& g : kRotationGroups) {
        const JointLimits& l = joint_limits(g.joints[0]);
        EulerAngles reference = EulerAngles::Zero();
        for (int i = 0; i < g.count; ++i) reference[i] = body.standing_config[g.first_dof + i];
        EulerAngles sum = EulerAngles::Zero();
        for (int k = 0; k < g.joint_count; ++k)
            sum += euler_from_quat_near(pose.local[g.joints[k]], l.order, reference);
        const EulerAngles mean = sum / g.joint_count;
        for (int i = 0; i < g.count; ++i) q[g.first_dof + i] = mean[i];
    }
    return clamp ? clamp_to_bounds(body, q) : q;
}

CorrectorFactory make_ik_corrector(const IkOptions& options) {
    return [options](const Skeleton& skeleton,
                     const ReachParams& params) -> Result<std::unique_ptr<MotionCorrector>> {
        REACHDB_TRY(options.validate());
        REACHDB_ASSIGN_OR_RETURN(auto body, make_reach_body(skeleton));
        return std::unique_ptr<MotionCorrector>(new IkCorrector(std::move(body), params, options));
    };
}

}  // namespace reachdb::nn
