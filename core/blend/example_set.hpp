#pragma once
// Example motions for motion blending (Rose, Cohen & Bodenheimer 1998; Kovar
// & Gleicher 2004): each example's reach parameters as a point in a scaled
// parameter space, and the blend of examples by weights into the keyframes
// and duration of one motion, in the form the network's synthesis produces
// (nn::KeyframeRequest), so the same spline, end anchoring and IK apply.
//
// Parameter space: height, velocity, goal x, y, z and the goal rotation's
// quaternion (w, x, y, z in the w >= 0 hemisphere), 9 axes, each divided by
// its standard deviation over the examples; an axis that does not vary
// (spread 0) gets scale 0 and plays no part.
#include <span>
#include <string>
#include <vector>

#include "core/nn/synthesis.hpp"

namespace reachdb::blend {

inline constexpr int kParamAxes = 9;
using ParamPoint = Eigen::Matrix<double, kParamAxes, 1>;

// The unscaled parameter point of a request.
ParamPoint param_point(const ReachParams& p);

// Examples a blend draws from: the motions are held by the caller (they
// must outlive the set), their parameter points here, scaled.
class ExampleSet {
  public:
    // Every motion needs kKeyframeCount keyframes and a positive duration.
    static Result<ExampleSet> make(std::span<const Motion> motions);

    std::size_t size() const { return motions_.size(); }
    const Motion& motion(std::size_t i) const { return motions_[i]; }
    // The scaled point of example i and of a request.
    const ParamPoint& point(std::size_t i) const { return points_[i]; }
    ParamPoint scaled(const ReachParams& p) const { return param_point(p).cwiseProduct(scale_); }
    const ParamPoint& scale() const { return scale_; }
    // The k nearest examples of a scaled point, nearest first, with their
    // distances (brute force over the examples: 9 axes, O(n) per request).
    void nearest(const ParamPoint& q, std::size_t k, std::vector<std::size_t>& index,
                 std::vector<double>& distance) const;
    // Bytes of the parameter points (the keyframes are the caller's).
    std::size_t point_bytes() const { return points_.size() * sizeof(ParamPoint); }

  private:
    std::span<const Motion> motions_;
    std::vector<ParamPoint, Eigen::aligned_allocator<ParamPoint>> points_;
    ParamPoint scale_ = ParamPoint::Zero();
};

// Which examples a request blends and how much of each.
struct BlendWeights {
    std::vector<std::size_t> examples;
    std::vector<double> weights;  // sum to one
    // The method's own rule did not apply (a barycentric request outside the
    // goals' hull); `note` says what was used instead.
    bool fallback = false;
    std::string note;
};

// The weighted blend: keyframe k of the result from keyframe k of each
// example (the keyframes sit at the same normalised times t = k/10 of every
// motion, so this is the time alignment); the root position linearly, each
// example's scaled by the request's height over its own, each
// joint's quaternion as the normalised weighted sum with every example's
// quaternion in the hemisphere of the largest weight's; the duration the
// weighted sum of the examples'.
nn::KeyframeRequest blend_keyframes(const ExampleSet& set, const BlendWeights& weights,
                                    const ReachParams& request);

}  // namespace reachdb::blend
