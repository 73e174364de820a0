#include "core/nn/synthesis.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <optional>

#include "core/forward_kinematics.hpp"
#include "core/generate/min_jerk.hpp"
#include "core/generate/reach_generator.hpp"
#include "core/limit_projection.hpp"
#include "core/nn/keyframe_spline.hpp"
#include "core/nn/network_model.hpp"
#include "core/postures.hpp"
#include "core/text.hpp"

namespace reachdb::nn {

namespace {
// A handful of motions takes well under a millisecond; threads would only add wake-up latency.
constexpr long kParallelMinMotions = 16;

struct Measured {
    SynthesisResiduals residuals;
    double path_length_m = 0;
    double straight_m = 0;
};

// Heel and toe tip of both feet, world space.
std::array<Vec3, 4> foot_points_ws(const Skeleton& sk, const WorldPose& w) {
    return {to_world(w, kLeftFoot, sk.heel_ls), to_world(w, kLeftFoot, sk.toe_tip_ls),
            to_world(w, kRightFoot, sk.heel_ls), to_world(w, kRightFoot, sk.toe_tip_ls)};
}

// The joints whose world transforms a measurement reads, with their ancestors.
using JointSet = std::array<bool, kJointCount>;
constexpr JointSet joints_to(std::initializer_list<int> targets) {
    JointSet set{};
    for (int t : targets)
        for (int j = t; j >= 0; j = kJointParents[std::size_t(j)]) set[std::size_t(j)] = true;
    return set;
}
constexpr JointSet kFeetJoints = joints_to({kLeftFoot, kRightFoot});  // 7 of the 22
constexpr JointSet kPalmJoints = joints_to({kRightHand});             // 8
constexpr JointSet kFeetAndPalmJoints = joints_to({kLeftFoot, kRightFoot, kRightHand});

// A quaternion this close to unit length passes unpack_pose's check (1e-2,
// core/pose.cpp) with room to spare; anything else is left to unpack_pose.
constexpr double kSurelyUnitTolerance = 1e-3;

// unpack_pose + forward_kinematics for the joints in `needed` only (the
// others are left unset): the same operations, so the same bits for them, at
// a third of the cost for the feet. A vector that is not plainly valid goes
// through unpack_pose, which fails exactly as before.
Result<WorldPose> world_of(const Skeleton& sk, const PoseVector& v, const JointSet& needed) {
    bool plain = true;
    for (float x : v) plain = plain && std::isfinite(x);
    for (int j = 0; j < kJointCount && plain; ++j) {
        const float* q = &v[std::size_t(joint_quat_index(j))];
        plain = std::abs(Quat(q[0], q[1], q[2], q[3]).norm() - 1.0) <= kSurelyUnitTolerance;
    }
    std::optional<Pose> checked;
    if (!plain) {
        REACHDB_ASSIGN_OR_RETURN(auto pose, unpack_pose(v));
        checked = pose;
    }
    WorldPose w;
    for (int j = 0; j < kJointCount; ++j) {
        if (!needed[std::size_t(j)]) continue;
        const float* q = &v[std::size_t(joint_quat_index(j))];
        const Quat local = checked ? checked->local[j] : Quat(q[0], q[1], q[2], q[3]).normalized();
        const int parent = kJointParents[std::size_t(j)];
        if (parent < 0) {
            w.position_ws[j] = checked ? checked->root_ws : Vec3(v[0], v[1], v[2]);
            w.rotation_ws[j] = local;
        } else {
            w.position_ws[j] = w.position_ws[parent] + w.rotation_ws[parent] * sk.offset_ls[j];
            w.rotation_ws[j] = w.rotation_ws[parent] * local;
        }
    }
    return w;
}

Result<SynthesisResiduals> residuals_of(const Skeleton& sk, const ReachParams& p,
                                        const std::vector<PoseVector>& frames) {
    SynthesisResiduals r;
    const std::size_t n = frames.size();
    REACHDB_ASSIGN_OR_RETURN(
        auto first, world_of(sk, frames.front(), n == 1 ? kFeetAndPalmJoints : kFeetJoints));
    const auto feet0 = foot_points_ws(sk, first);
    r.foot_slide_m = 0;  // the first frame slides by nothing
    WorldPose last = first;
    for (std::size_t f = 1; f < n; ++f) {
        const bool is_last = f + 1 == n;
        REACHDB_ASSIGN_OR_RETURN(
            auto w, world_of(sk, frames[f], is_last ? kFeetAndPalmJoints : kFeetJoints));
        const auto feet = foot_points_ws(sk, w);
        for (std::size_t i = 0; i < feet.size(); ++i)
            r.foot_slide_m = std::max(r.foot_slide_m, (feet[i] - feet0[i]).norm());
        if (is_last) last = w;
    }
    r.hand_position_m = (palm_position_ws(sk, last) - p.goal_ws).norm();
    r.hand_rotation_rad = rotation_angle_between(palm_rotation_ws(last), p.goal_rot);
    return r;
}

Result<double> palm_path_length_m(const Skeleton& sk, const KeyframeSpline& spline, int samples,
                                  double& straight_m) {
    double length = 0;
    Vec3 previous = Vec3::Zero(), first = Vec3::Zero();
    for (int s = 0; s <= samples; ++s) {
        REACHDB_ASSIGN_OR_RETURN(
            auto w, world_of(sk, evaluate_pose(spline, double(s) / samples), kPalmJoints));
        const Vec3 palm = palm_position_ws(sk, w);
        if (s == 0)
            first = palm;
        else
            length += (palm - previous).norm();
        previous = palm;
    }
    straight_m = (previous - first).norm();
    return length;
}

Status synthesize_one(const Skeleton& sk, const ReachParams& p, const PoseVector* keyframes,
                      double duration_s, const SynthesisParams& params, SynthesizedMotion& out) {
    REACHDB_ASSIGN_OR_RETURN(
        auto spline, fit_keyframe_spline(std::span<const PoseVector>(keyframes, kKeyframeCount)));
    double straight_m = 0;
    REACHDB_ASSIGN_OR_RETURN(auto length,
                             palm_path_length_m(sk, spline, params.path_samples, straight_m));
    ReachTiming timing = clip_timing(length, p.velocity_mps);
    if (std::isfinite(duration_s)) {
        const double scale = duration_s / timing.duration_s();
        timing.lead_s *= scale, timing.hand_s *= scale, timing.settle_s *= scale;
    }
    // Frames exactly 1/fps apart: the duration rounds up to a whole frame.
    const int intervals = std::max(1, int(std::ceil(timing.duration_s() * params.fps - 1e-9)));
    Motion& m = out.motion;
    m.source = MotionSource::kNetwork;
    m.params = p;
    m.fps = params.fps;
    m.duration_s = intervals / params.fps;
    m.keyframes.assign(keyframes, keyframes + kKeyframeCount);
    m.frames = sample_frames(spline, intervals + 1);
    // The spline passes through them up to the QR solve's rounding; make the ends exact.
    m.frames.front() = keyframes[0];
    m.frames.back() = keyframes[kKeyframeCount - 1];

    REACHDB_ASSIGN_OR_RETURN(auto before, residuals_of(sk, p, m.frames));
    out.before = before;
    out.after = before;
    const bool correct = params.post_process && params.corrector;
    std::unique_ptr<MotionCorrector> corrector;
    if (correct) {
        REACHDB_ASSIGN_OR_RETURN(auto made, params.corrector(sk, p));
        corrector = std::move(made);
        // Every frame inside the joint ranges (the first is the standing
        // start, already inside): the network misses the zero-width angles
        // (clavicle, forearm and wrist twist) in every motion.
        REACHDB_TRY(project_frames_to_limits(m.frames, 1));
        REACHDB_ASSIGN_OR_RETURN(auto end_pose, unpack_pose(m.frames.back()));
        REACHDB_ASSIGN_OR_RETURN(auto corrected, corrector->correct_end(end_pose));
        blend_end_correction(m.frames, pack_pose(corrected), params.fps, timing);
    }
    anchor_ends(m.frames, params.fps, timing);
    if (correct) {
        // A quaternion blend between two in-range poses can leave a range;
        // the corrected end is inside (the IK keeps its DOFs in bounds).
        REACHDB_TRY(project_frames_to_limits(m.frames, 1, long(m.frames.size()) - 1));
        // The blends move the hips; the legs follow so the feet stay put. The
        // first frame is the standing start, already planted.
        REACHDB_TRY(corrector->plant_feet(m.frames, params.fps));
        REACHDB_TRY(corrector->set_body_language(m.frames, params.fps, timing));
        REACHDB_TRY(corrector->push_apart(m.frames, params.fps, timing));
        REACHDB_ASSIGN_OR_RETURN(auto after, residuals_of(sk, p, m.frames));
        out.after = after;
        out.post_processed = true;
    }
    m.metrics.hand_position_error_m = out.after.hand_position_m;
    m.metrics.hand_rotation_error_rad = out.after.hand_rotation_rad;
    m.metrics.max_foot_slide_m = out.after.foot_slide_m;
    if (straight_m > 0) m.metrics.path_straightness = length / straight_m;
    return {};
}
}  // namespace

Status SynthesisParams::validate() const {
    if (!valid_fps(fps))
        return Error{cat("frame rate ", fps, " fps: valid is 0 < fps <= ", kMaxFps)};
    if (path_samples < 1) return Error{cat("path samples ", path_samples, ": valid is at least 1")};
    return {};
}

double min_jerk_weight(double tau) { return min_jerk_fraction(tau); }

double eased(double t_s, double t0_s, double t1_s) {
    if (!(t1_s > t0_s)) return t_s >= t1_s ? 1.0 : 0.0;
    return min_jerk_weight(std::clamp((t_s - t0_s) / (t1_s - t0_s), 0.0, 1.0));
}

ReachTiming clip_timing(double path_length_m, double velocity_mps) {
    const GenerateOptions g;
    return plan_reach_timing(path_length_m, velocity_mps, g.body_language.gaze_lead_s, g.timing);
}

double clip_duration_s(double path_length_m, double velocity_mps) {
    return clip_timing(path_length_m, velocity_mps).duration_s();
}

void anchor_ends(std::vector<PoseVector>& frames, double fps, const ReachTiming& timing) {
    const std::size_t n = frames.size();
    if (n < 2) return;
    const PoseVector start = frames.front(), end = frames.back();
    const double depart_s = timing.lead_s, released_s = depart_s + kDepartFraction * timing.hand_s;
    const double arrive_s = timing.lead_s + timing.hand_s;
    const double easing_s = arrive_s - kArriveFraction * timing.hand_s;
    for (std::size_t f = 1; f + 1 < n; ++f) {
        const double t = double(f) / fps;
        const double to_start = 1 - eased(t, depart_s, released_s);
        const double to_end = eased(t, easing_s, arrive_s);
        PoseVector& v = frames[f];
        if (to_end >= 1) {
            v = end;  // exactly, not up to the slerp's rounding
            continue;
        }
        const auto ease = [&v](const PoseVector& target, double w, bool head_too) {
            if (w <= 0) return;
            for (int c = 0; c < 3; ++c) v[c] += float(w * (target[c] - v[c]));
            for (int j = 0; j < kJointCount; ++j) {
                if (!head_too && (j == kNeck || j == kHead)) continue;
                const int q = joint_quat_index(j);
                const Quat a = Quat(v[q], v[q + 1], v[q + 2], v[q + 3]).normalized();
                const Quat b(target[q], target[q + 1], target[q + 2], target[q + 3]);
                const Quat r = canonical(a.slerp(w, b.normalized()).normalized());
                v[q] = float(r.w()), v[q + 1] = float(r.x()), v[q + 2] = float(r.y()),
                v[q + 3] = float(r.z());
            }
        };
        ease(start, to_start, false);
        ease(end, to_end, true);
    }
}

void blend_end_correction(std::vector<PoseVector>& frames, const PoseVector& end_corrected,
                          double fps, const ReachTiming& timing) {
    if (frames.empty()) return;
    const PoseVector end = frames.back();
    const int n = int(frames.size());
    std::array<Quat, kJointCount> delta;  // world-of-parent delta: corrected = delta * original
    for (int j = 0; j < kJointCount; ++j) {
        const int q = joint_quat_index(j);
        const Quat a(end[q], end[q + 1], end[q + 2], end[q + 3]);
        const Quat b(end_corrected[q], end_corrected[q + 1], end_corrected[q + 2],
                     end_corrected[q + 3]);
        delta[std::size_t(j)] = (b.normalized() * a.normalized().conjugate()).normalized();
    }
    for (int f = 0; f < n; ++f) {
        const double w =
            f + 1 == n ? 1.0 : eased(f / fps, timing.lead_s, timing.lead_s + timing.hand_s);
        PoseVector& v = frames[std::size_t(f)];
        for (int c = 0; c < 3; ++c) v[c] += float(w * (end_corrected[c] - end[c]));
        for (int j = 0; j < kJointCount; ++j) {
            const int q = joint_quat_index(j);
            const Quat orig(v[q], v[q + 1], v[q + 2], v[q + 3]);
            const Quat r =
                canonical((Quat::Identity().slerp(w, delta[std::size_t(j)]) * orig.normalized())
                              .normalized());
            v[q] = float(r.w()), v[q + 1] = float(r.x()), v[q + 2] = float(r.y()),
            v[q + 3] = float(r.z());
        }
    }
    frames.back() = end_corrected;  // exactly, not up to the slerp's rounding
}

Result<std::vector<SynthesizedMotion>> synthesize(const NetworkChain& chain,
                                                  std::span<const ReachParams> requests,
                                                  const SynthesisParams& params) {
    REACHDB_TRY(params.validate());
    REACHDB_TRY(chain.validate_shape());  // weights are checked where a chain is made or loaded
    const long n = long(requests.size());
    MatrixRM starts(n, kPoseDims), conditions(n, kConditionDims);
    for (long i = 0; i < n; ++i) {
        const ReachParams& p = requests[std::size_t(i)];
        if (Status s = p.validate(); !s.ok())
            return Error{cat("request ", i, ": ", s.error().message), s.error().kind};
        REACHDB_ASSIGN_OR_RETURN(auto sk, make_skeleton(p.height_m));
        const PoseVector start = pack_pose(standing_pose(sk));
        for (int c = 0; c < kPoseDims; ++c) starts(i, c) = start[std::size_t(c)];
        conditions.row(i) = condition_row(p);
    }
    // Each row's keyframes are the same bits whatever shares its batch (affine_rows).
    MatrixRM keyframes;
    run_chain(chain, starts, conditions, keyframes);
    std::vector<KeyframeRequest> made(requests.size());
    for (long i = 0; i < n; ++i) {
        KeyframeRequest& r = made[std::size_t(i)];
        r.params = requests[std::size_t(i)];
        for (int k = 0; k < kKeyframeCount; ++k)
            for (int c = 0; c < kPoseDims; ++c)
                r.keyframes[std::size_t(k)][std::size_t(c)] = keyframes(i, k * kPoseDims + c);
    }
    return synthesize_keyframes(made, params);
}

Result<std::vector<SynthesizedMotion>> synthesize_keyframes(
    std::span<const KeyframeRequest> requests, const SynthesisParams& params) {
    REACHDB_TRY(params.validate());
    const long n = long(requests.size());
    std::vector<Skeleton> skeletons;
    skeletons.reserve(requests.size());
    for (long i = 0; i < n; ++i) {
        const ReachParams& p = requests[std::size_t(i)].params;
        if (Status s = p.validate(); !s.ok())
            return Error{cat("request ", i, ": ", s.error().message), s.error().kind};
        REACHDB_ASSIGN_OR_RETURN(auto sk, make_skeleton(p.height_m));
        skeletons.push_back(std::move(sk));
    }
    std::vector<SynthesizedMotion> out(requests.size());
    std::vector<Status> status(requests.size());
    const auto one = [&](long i) {
        const KeyframeRequest& r = requests[std::size_t(i)];
        status[std::size_t(i)] =
            synthesize_one(skeletons[std::size_t(i)], r.params, r.keyframes.data(), r.duration_s,
                           params, out[std::size_t(i)]);
    };
    // Motions are independent; each is computed whole by one thread. A few
    // run without an OpenMP region (even on one thread it costs futex calls).
    if (n >= kParallelMinMotions) {
#pragma omp parallel for schedule(dynamic, 16)
        for (long i = 0; i < n; ++i) one(i);
    } else {
        for (long i = 0; i < n; ++i) one(i);
    }
    for (long i = 0; i < n; ++i)
        if (!status[std::size_t(i)].ok())
            return Error{cat("request ", i, ": ", status[std::size_t(i)].error().message)};
    return out;
}

MotionMaker chain_maker(const NetworkChain& chain) {
    return [&chain](std::span<const ReachParams> requests, const SynthesisParams& params) {
        return synthesize(chain, requests, params);
    };
}

}  // namespace reachdb::nn
