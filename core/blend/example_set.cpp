#include "core/blend/example_set.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/math.hpp"
#include "core/text.hpp"

namespace reachdb::blend {

ParamPoint param_point(const ReachParams& p) {
    const Quat q = canonical(p.goal_rot.normalized());
    ParamPoint x;
    x << p.height_m, p.velocity_mps, p.goal_ws.x(), p.goal_ws.y(), p.goal_ws.z(), q.w(), q.x(),
        q.y(), q.z();
    return x;
}

Result<ExampleSet> ExampleSet::make(std::span<const Motion> motions) {
    if (motions.empty()) return Error{"no example motions: valid is at least one"};
    ExampleSet set;
    set.motions_ = motions;
    set.points_.reserve(motions.size());
    ParamPoint sum = ParamPoint::Zero(), sum2 = ParamPoint::Zero();
    for (std::size_t i = 0; i < motions.size(); ++i) {
        const Motion& m = motions[i];
        if (m.keyframes.size() != std::size_t(kKeyframeCount))
            return Error{cat("example ", i, " has ", m.keyframes.size(), " keyframes: valid is ",
                             kKeyframeCount)};
        if (!(m.duration_s > 0) || !std::isfinite(m.duration_s))
            return Error{cat("example ", i, " has duration ", m.duration_s,
                             " s: valid is a positive number")};
        set.points_.push_back(param_point(m.params));
        sum += set.points_.back();
        sum2 += set.points_.back().cwiseAbs2();
    }
    const double n = double(motions.size());
    // An axis narrower than this (rounding of stored parameters) does not vary.
    constexpr double kMinSpread = 1e-9;
    for (int a = 0; a < kParamAxes; ++a) {
        const double mean = sum[a] / n;
        const double spread = std::sqrt(std::max(0.0, sum2[a] / n - mean * mean));
        set.scale_[a] = spread > kMinSpread ? 1 / spread : 0;
    }
    for (ParamPoint& x : set.points_) x = x.cwiseProduct(set.scale_);
    return set;
}

void ExampleSet::nearest(const ParamPoint& q, std::size_t k, std::vector<std::size_t>& index,
                         std::vector<double>& distance) const {
    k = std::min(k, points_.size());
    std::vector<std::pair<double, std::size_t>> d2(points_.size());
    for (std::size_t i = 0; i < points_.size(); ++i) d2[i] = {(points_[i] - q).squaredNorm(), i};
    std::partial_sort(d2.begin(), d2.begin() + std::ptrdiff_t(k), d2.end());
    index.resize(k);
    distance.resize(k);
    for (std::size_t i = 0; i < k; ++i) {
        index[i] = d2[i].second;
        distance[i] = std::sqrt(d2[i].first);
    }
}

nn::KeyframeRequest blend_keyframes(const ExampleSet& set, const BlendWeights& weights,
                                    const ReachParams& request) {
    assert(!weights.examples.empty() && weights.examples.size() == weights.weights.size());
    const std::size_t n = weights.examples.size();
    std::size_t lead = 0;  // the hemisphere of the largest weight
    for (std::size_t i = 1; i < n; ++i)
        if (std::abs(weights.weights[i]) > std::abs(weights.weights[lead])) lead = i;
    nn::KeyframeRequest out;
    out.params = request;
    out.duration_s = 0;
    for (std::size_t i = 0; i < n; ++i)
        out.duration_s += weights.weights[i] * set.motion(weights.examples[i]).duration_s;
    for (int k = 0; k < kKeyframeCount; ++k) {
        PoseVector& v = out.keyframes[std::size_t(k)];
        const auto of = [&](std::size_t i) -> const PoseVector& {
            return set.motion(weights.examples[i]).keyframes[std::size_t(k)];
        };
        // Each example's root scaled to the request's body (segment lengths
        // scale with height, core/skeleton.hpp): a taller example's pelvis
        // would otherwise lift the request's feet off the floor.
        for (int c = 0; c < 3; ++c) {
            double x = 0;
            for (std::size_t i = 0; i < n; ++i) {
                const double scale =
                    request.height_m / set.motion(weights.examples[i]).params.height_m;
                x += weights.weights[i] * scale * of(i)[std::size_t(c)];
            }
            v[std::size_t(c)] = float(x);
        }
        for (int j = 0; j < kJointCount; ++j) {
            const std::size_t q = std::size_t(joint_quat_index(j));
            const auto quat = [&](std::size_t i) {
                const PoseVector& p = of(i);
                return Eigen::Vector4d(p[q], p[q + 1], p[q + 2], p[q + 3]);
            };
            const Eigen::Vector4d ref = quat(lead);
            Eigen::Vector4d s = Eigen::Vector4d::Zero();
            for (std::size_t i = 0; i < n; ++i) {
                const Eigen::Vector4d qi = quat(i);
                s += weights.weights[i] * (qi.dot(ref) < 0 ? -qi : qi);
            }
            // Weights of both signs (RBF) can cancel; the lead example's rotation then.
            constexpr double kMinNorm = 1e-6;
            s = s.norm() > kMinNorm ? s.normalized() : ref.normalized();
            for (std::size_t c = 0; c < 4; ++c) v[q + c] = float(s[Eigen::Index(c)]);
        }
    }
    // Weights of both signs can extrapolate the duration past zero; the shortest example's then.
    if (!(out.duration_s > 0)) {
        out.duration_s = set.motion(weights.examples[0]).duration_s;
        for (std::size_t i = 1; i < n; ++i)
            out.duration_s = std::min(out.duration_s, set.motion(weights.examples[i]).duration_s);
    }
    return out;
}

}  // namespace reachdb::blend
