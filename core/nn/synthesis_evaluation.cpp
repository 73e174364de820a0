#include "core/nn/synthesis_evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <utility>

#include "core/forward_kinematics.hpp"
#include "core/generate/motion_metrics.hpp"
#include "core/generate/naturalness.hpp"
#include "core/text.hpp"

namespace reachdb::nn {

namespace {

struct MotionFigures {
    bool ok = false;
    double hand_position_m = NAN, hand_rotation_rad = NAN, joint_position_m = NAN,
           foot_slide_m = NAN, min_clearance_m = NAN, limit_violation_rad = NAN, pose_mse = NAN,
           jerk_mps3 = NAN;
    double head_goal_angle_rad = NAN, end_hand_speed_mps = NAN, end_drift_m = NAN,
           knee_first_step_rad = NAN;
    // 1 or 0; NaN where not measured (trunk: a lean too small to judge).
    double gaze_leads = NAN, trunk_toward = NAN, free_arm_natural = NAN;
};

// The share of 1s among the finite values; NaN when there are none.
double rate_of(const std::vector<double>& v) {
    double yes = 0, n = 0;
    for (double x : v)
        if (std::isfinite(x)) yes += x, n += 1;
    return n > 0 ? yes / n : NAN;
}

Spread spread_of(std::vector<double> v) {
    Spread s;
    v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }),
            v.end());
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    double sum = 0;
    for (double x : v) sum += x;
    s.mean = sum / double(v.size());
    auto at = [&](double q) {
        const auto rank = std::size_t(std::ceil(q * double(v.size())));
        return v[std::max<std::size_t>(rank, 1) - 1];
    };
    s.min = v.front();
    s.p5 = at(0.05);
    s.p95 = at(0.95);
    s.max = v.back();
    return s;
}

// Each figure of a motion and the summary field it is summarised into.
constexpr std::pair<double MotionFigures::*, Spread MotionErrorSummary::*> kSpreads[] = {
    {&MotionFigures::hand_position_m, &MotionErrorSummary::hand_position_m},
    {&MotionFigures::hand_rotation_rad, &MotionErrorSummary::hand_rotation_rad},
    {&MotionFigures::joint_position_m, &MotionErrorSummary::joint_position_m},
    {&MotionFigures::foot_slide_m, &MotionErrorSummary::foot_slide_m},
    {&MotionFigures::min_clearance_m, &MotionErrorSummary::min_clearance_m},
    {&MotionFigures::limit_violation_rad, &MotionErrorSummary::limit_violation_rad},
    {&MotionFigures::pose_mse, &MotionErrorSummary::pose_mse},
    {&MotionFigures::jerk_mps3, &MotionErrorSummary::jerk_mps3},
    {&MotionFigures::head_goal_angle_rad, &MotionErrorSummary::head_goal_angle_rad},
    {&MotionFigures::end_hand_speed_mps, &MotionErrorSummary::end_hand_speed_mps},
    {&MotionFigures::end_drift_m, &MotionErrorSummary::end_drift_m},
    {&MotionFigures::knee_first_step_rad, &MotionErrorSummary::knee_first_step_rad},
};
constexpr std::pair<double MotionFigures::*, double MotionErrorSummary::*> kRates[] = {
    {&MotionFigures::gaze_leads, &MotionErrorSummary::gaze_leads_rate},
    {&MotionFigures::trunk_toward, &MotionErrorSummary::trunk_toward_rate},
    {&MotionFigures::free_arm_natural, &MotionErrorSummary::free_arm_natural_rate},
};

MotionErrorSummary summarise(const std::vector<MotionFigures>& figures,
                             const SynthesisEvaluationParams& p) {
    MotionErrorSummary s;
    std::vector<const MotionFigures*> measured;
    long collisions = 0, violations = 0;
    for (const MotionFigures& f : figures) {
        if (!f.ok) {
            ++s.failed;
            continue;
        }
        measured.push_back(&f);
        collisions += f.min_clearance_m < p.clearance_margin_m;
        violations += f.limit_violation_rad > p.limit_tolerance_rad;
    }
    s.motions = long(measured.size());
    const auto column = [&](double MotionFigures::*figure) {
        std::vector<double> v;
        v.reserve(measured.size());
        for (const MotionFigures* f : measured) v.push_back(f->*figure);
        return v;
    };
    for (const auto& [figure, spread] : kSpreads) s.*spread = spread_of(column(figure));
    for (const auto& [figure, rate] : kRates) s.*rate = rate_of(column(figure));
    if (s.motions > 0) {
        s.collision_rate = double(collisions) / double(s.motions);
        s.limit_violation_rate = double(violations) / double(s.motions);
    }
    return s;
}

Result<WorldPose> world_of(const Skeleton& sk, const PoseVector& v) {
    REACHDB_ASSIGN_OR_RETURN(auto pose, unpack_pose(v));
    return forward_kinematics(sk, pose);
}

// The two dense frames around keyframe time k/10 of a motion and the weight of the second.
struct FramePair {
    std::size_t f0, f1;
    double w;
};
FramePair frames_at_keyframe(const Motion& m, int k) {
    const std::size_t n = m.frames.size();
    const double at = double(k) / double(kKeyframeCount - 1) * double(n - 1);
    const std::size_t f0 = std::min(std::size_t(std::floor(at)), n - 1);
    return {f0, std::min(f0 + 1, n - 1), at - double(f0)};
}

// The joint world positions at keyframe time k/10 of the dense frames.
Result<std::array<Vec3, kJointCount>> joints_at_keyframe(const Skeleton& sk, const Motion& m,
                                                         int k) {
    const FramePair at = frames_at_keyframe(m, k);
    REACHDB_ASSIGN_OR_RETURN(auto a, world_of(sk, m.frames[at.f0]));
    REACHDB_ASSIGN_OR_RETURN(auto b, world_of(sk, m.frames[at.f1]));
    std::array<Vec3, kJointCount> p;
    for (std::size_t j = 0; j < p.size(); ++j)
        p[j] = (1 - at.w) * a.position_ws[j] + at.w * b.position_ws[j];
    return p;
}

// The pose vector at keyframe time k/10: of the keyframes when the motion
// has no dense frames (a library's training data), else of the frames.
PoseVector pose_at_keyframe(const Motion& m, int k) {
    if (m.frames.empty()) return m.keyframes[std::size_t(k)];
    const FramePair at = frames_at_keyframe(m, k);
    PoseVector v;
    for (std::size_t c = 0; c < v.size(); ++c)
        v[c] = float((1 - at.w) * m.frames[at.f0][c] + at.w * m.frames[at.f1][c]);
    return v;
}

// Mean joint distance at the keyframe times (see the header).
Result<double> joint_position_error_m(const Skeleton& sk, const Motion& truth,
                                      const Motion& synth) {
    double sum = 0;
    for (int k = 0; k < kKeyframeCount; ++k) {
        std::array<Vec3, kJointCount> gt;
        if (truth.frames.empty()) {
            REACHDB_ASSIGN_OR_RETURN(auto w, world_of(sk, truth.keyframes[std::size_t(k)]));
            for (std::size_t j = 0; j < gt.size(); ++j) gt[j] = w.position_ws[j];
        } else {
            REACHDB_ASSIGN_OR_RETURN(gt, joints_at_keyframe(sk, truth, k));
        }
        REACHDB_ASSIGN_OR_RETURN(auto p, joints_at_keyframe(sk, synth, k));
        for (std::size_t j = 0; j < gt.size(); ++j) sum += (p[j] - gt[j]).norm();
    }
    return sum / double(kKeyframeCount * kJointCount);
}

// Pose-vector MSE at the keyframe times 1..10 (see the header).
double pose_mse(const Motion& truth, const Motion& synth) {
    double sum = 0;
    for (int k = 1; k < kKeyframeCount; ++k) {
        const PoseVector gt = pose_at_keyframe(truth, k);
        PoseVector v = pose_at_keyframe(synth, k);
        for (int j = 0; j < kJointCount; ++j) {
            const std::size_t q = std::size_t(joint_quat_index(j));
            double dot = 0;
            for (std::size_t c = 0; c < 4; ++c) dot += double(v[q + c]) * gt[q + c];
            if (dot < 0)
                for (std::size_t c = 0; c < 4; ++c) v[q + c] = -v[q + c];
        }
        for (int c = 0; c < kPoseDims; ++c) {
            const double d = double(v[std::size_t(c)]) - gt[std::size_t(c)];
            sum += d * d;
        }
    }
    return sum / double((kKeyframeCount - 1) * kPoseDims);
}

Result<MotionFigures> measure(const Motion& truth, const Motion& synth) {
    REACHDB_ASSIGN_OR_RETURN(auto body, make_reach_body(truth.params.height_m));
    REACHDB_ASSIGN_OR_RETURN(auto metrics, measure_motion(body, synth));
    REACHDB_ASSIGN_OR_RETURN(auto joint, joint_position_error_m(body.skeleton, truth, synth));
    REACHDB_ASSIGN_OR_RETURN(auto natural, measure_naturalness(body.skeleton, synth));
    MotionFigures f;
    f.ok = true;
    f.hand_position_m = metrics.hand_position_error_m;
    f.hand_rotation_rad = metrics.hand_rotation_error_rad;
    f.joint_position_m = joint;
    f.foot_slide_m = metrics.max_foot_slide_m;
    f.min_clearance_m = metrics.min_clearance_m;
    f.limit_violation_rad = metrics.limit_violation_rad;
    f.pose_mse = pose_mse(truth, synth);
    f.jerk_mps3 = metrics.jerk_mps3;
    f.head_goal_angle_rad = natural.head_goal_angle_end_rad;
    f.end_hand_speed_mps = natural.end_palm_speed_mps;
    f.end_drift_m = natural.end_drift_m;
    f.knee_first_step_rad = natural.knee_first_step_rad;
    f.gaze_leads = natural.gaze_leads;
    constexpr double kTowardRad = kPi / 2;  // the lean's direction within 90 deg of the goal's
    if (std::isfinite(natural.trunk_lean_goal_angle_rad))
        f.trunk_toward = natural.trunk_lean_goal_angle_rad <= kTowardRad;
    f.free_arm_natural = natural.free_arm_natural;
    return f;
}

// Synthesized motions of a batch of requests; a batch the corrector refuses
// is redone one motion at a time, so one hard request costs only itself.
std::vector<std::optional<SynthesizedMotion>> synthesize_each(const MotionMaker& maker,
                                                              std::span<const ReachParams> requests,
                                                              const SynthesisParams& sp) {
    std::vector<std::optional<SynthesizedMotion>> out(requests.size());
    auto all = maker(requests, sp);
    if (all) {
        for (std::size_t i = 0; i < requests.size(); ++i) out[i] = std::move((*all)[i]);
        return out;
    }
    for (std::size_t i = 0; i < requests.size(); ++i)
        if (auto one = maker(requests.subspan(i, 1), sp)) out[i] = std::move((*one)[0]);
    return out;
}

Result<MotionErrorSummary> evaluate_one_way(const MotionMaker& maker, std::span<const Motion> truth,
                                            const CorrectorFactory& corrector,
                                            const SynthesisEvaluationParams& p) {
    SynthesisParams sp;
    sp.fps = p.fps;
    sp.corrector = corrector;
    sp.post_process = bool(corrector);
    std::vector<MotionFigures> figures(truth.size());
    double making_s = 0;
    for (std::size_t start = 0; start < truth.size(); start += std::size_t(p.batch)) {
        const std::size_t n = std::min(std::size_t(p.batch), truth.size() - start);
        std::vector<ReachParams> requests;
        for (std::size_t i = 0; i < n; ++i) requests.push_back(truth[start + i].params);
        const auto begin = std::chrono::steady_clock::now();
        const auto synth = synthesize_each(maker, requests, sp);
        making_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
        std::vector<Status> status(n);
#pragma omp parallel for schedule(dynamic, 8)
        for (long i = 0; i < long(n); ++i) {
            const auto& s = synth[std::size_t(i)];
            if (!s) continue;  // counted as failed
            auto f = measure(truth[start + std::size_t(i)], s->motion);
            if (f)
                figures[start + std::size_t(i)] = *f;
            else
                status[std::size_t(i)] = f.error();
        }
        for (std::size_t i = 0; i < n; ++i)
            if (!status[i].ok())
                return Error{cat("motion ", start + i, ": ", status[i].error().message)};
        if (p.on_batch) p.on_batch(n);
    }
    MotionErrorSummary s = summarise(figures, p);
    if (!truth.empty()) s.seconds_per_motion = making_s / double(truth.size());
    return s;
}

}  // namespace

Status SynthesisEvaluationParams::validate() const {
    if (!(fps > 0) || !std::isfinite(fps))
        return Error{cat("fps ", fps, " is invalid: valid is a positive number")};
    if (!(clearance_margin_m >= 0) || !std::isfinite(clearance_margin_m))
        return Error{
            cat("clearance margin ", clearance_margin_m, " m is invalid: valid is 0 or more")};
    if (!(limit_tolerance_rad >= 0) || !std::isfinite(limit_tolerance_rad))
        return Error{
            cat("limit tolerance ", limit_tolerance_rad, " rad is invalid: valid is 0 or more")};
    if (batch < 1) return Error{cat("batch ", batch, " is invalid: valid is at least 1")};
    return {};
}

Result<SynthesisEvaluation> evaluate_synthesis(const NetworkChain& chain,
                                               std::span<const Motion> truth,
                                               const CorrectorFactory& corrector,
                                               const SynthesisEvaluationParams& params) {
    REACHDB_TRY(chain.validate_shape());
    return evaluate_synthesis(chain_maker(chain), truth, corrector, params);
}

Result<SynthesisEvaluation> evaluate_synthesis(const MotionMaker& maker,
                                               std::span<const Motion> truth,
                                               const CorrectorFactory& corrector,
                                               const SynthesisEvaluationParams& params) {
    REACHDB_TRY(params.validate());
    for (std::size_t i = 0; i < truth.size(); ++i)
        if (truth[i].keyframes.size() != std::size_t(kKeyframeCount))
            return Error{cat("motion ", i, " has ", truth[i].keyframes.size(),
                             " keyframes: valid is ", kKeyframeCount)};
    SynthesisEvaluation e;
    REACHDB_ASSIGN_OR_RETURN(auto before, evaluate_one_way(maker, truth, {}, params));
    e.before = before;
    if (corrector) {
        REACHDB_ASSIGN_OR_RETURN(auto after, evaluate_one_way(maker, truth, corrector, params));
        e.after = after;
    }
    std::vector<MotionFigures> reference;
    for (const Motion& m : truth) {
        MotionFigures f;
        f.ok = true;
        f.hand_position_m = m.metrics.hand_position_error_m;
        f.hand_rotation_rad = m.metrics.hand_rotation_error_rad;
        f.joint_position_m = 0;
        f.foot_slide_m = m.metrics.max_foot_slide_m;
        f.min_clearance_m = m.metrics.min_clearance_m;
        f.limit_violation_rad = m.metrics.limit_violation_rad;
        f.pose_mse = 0;
        f.jerk_mps3 = m.metrics.jerk_mps3;
        f.head_goal_angle_rad = m.metrics.head_goal_angle_rad;
        f.end_hand_speed_mps = m.metrics.end_hand_speed_mps;
        reference.push_back(f);
    }
    e.ground_truth = summarise(reference, params);
    return e;
}

}  // namespace reachdb::nn
