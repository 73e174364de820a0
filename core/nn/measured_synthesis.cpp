#include "core/nn/measured_synthesis.hpp"

#include <cmath>
#include <map>

#include "core/generate/motion_metrics.hpp"
#include "core/text.hpp"

namespace reachdb::nn {

namespace {
// As in synthesis.cpp: a handful of motions is faster on one thread.
constexpr long kParallelMinMotions = 16;

bool finite_motion(const Motion& m) {
    for (const auto* frames : {&m.keyframes, &m.frames})
        for (const PoseVector& v : *frames)
            for (float x : v)
                if (!std::isfinite(x)) return false;
    return true;
}

// Every stored metric finite: min clearance is +inf only without capsule pairs, never here.
bool finite_metrics(const MotionMetrics& mm) {
    for (double v : {mm.hand_position_error_m, mm.hand_rotation_error_rad, mm.min_clearance_m,
                     mm.max_foot_slide_m, mm.limit_violation_rad, mm.com_margin_m, mm.jerk_mps3,
                     mm.path_straightness})
        if (!std::isfinite(v)) return false;
    return true;
}

// The maker on the whole batch; when one request fails it, each request alone.
std::vector<Result<SynthesizedMotion>> synthesize_each(const MotionMaker& maker,
                                                       std::span<const ReachParams> requests,
                                                       const SynthesisParams& params) {
    std::vector<Result<SynthesizedMotion>> out;
    out.reserve(requests.size());
    auto all = maker(requests, params);
    if (all) {
        for (SynthesizedMotion& m : *all) out.emplace_back(std::move(m));
        return out;
    }
    for (std::size_t i = 0; i < requests.size(); ++i) {
        auto one = maker(requests.subspan(i, 1), params);
        if (one)
            out.emplace_back(std::move(one->front()));
        else
            out.emplace_back(one.error());
    }
    return out;
}
}  // namespace

Result<std::vector<MeasuredMotion>> synthesize_measured(const NetworkChain& chain,
                                                        std::span<const ReachParams> requests,
                                                        const SynthesisParams& params) {
    REACHDB_TRY(chain.validate_shape());
    return synthesize_measured(chain_maker(chain), requests, params);
}

Result<std::vector<MeasuredMotion>> synthesize_measured(const MotionMaker& maker,
                                                        std::span<const ReachParams> requests,
                                                        const SynthesisParams& params) {
    REACHDB_TRY(params.validate());
    std::vector<Result<SynthesizedMotion>> synthesized = synthesize_each(maker, requests, params);
    // One body per distinct height (a grid has a few), made before the parallel loop.
    std::map<double, ReachBody> bodies;
    for (const ReachParams& p : requests) {
        if (bodies.count(p.height_m)) continue;
        auto body = make_reach_body(p.height_m);
        if (body) bodies.emplace(p.height_m, std::move(*body));
    }
    const long n = long(requests.size());
    std::vector<MeasuredMotion> out(requests.size());
#pragma omp parallel for schedule(dynamic, 16) if (n >= kParallelMinMotions)
    for (long i = 0; i < n; ++i) {
        MeasuredMotion& m = out[std::size_t(i)];
        Result<SynthesizedMotion>& s = synthesized[std::size_t(i)];
        if (!s) {
            m.failure = s.error().message;
            continue;
        }
        m.before = s->before;
        m.after = s->after;
        m.post_processed = s->post_processed;
        Motion& motion = s->motion;
        if (!finite_motion(motion)) {
            m.failure = "the network produced a non-finite pose value";
            continue;
        }
        auto body = bodies.find(motion.params.height_m);
        if (body == bodies.end()) {
            m.failure = cat("no body for height ", motion.params.height_m, " m");
            continue;
        }
        auto metrics = measure_motion(body->second, motion);
        if (!metrics) {
            m.failure = metrics.error().message;
            continue;
        }
        if (!finite_metrics(*metrics)) {
            m.failure = "a quality metric is not finite";
            continue;
        }
        motion.metrics = *metrics;
        if (s->post_processed) {
            motion.metrics.uncorrected_hand_position_error_m = s->before.hand_position_m;
            motion.metrics.uncorrected_hand_rotation_error_rad = s->before.hand_rotation_rad;
            motion.metrics.uncorrected_foot_slide_m = s->before.foot_slide_m;
        }
        m.motion = std::move(motion);
    }
    return out;
}

}  // namespace reachdb::nn
