#include "core/blend/knn_blend.hpp"

#include <cmath>

namespace reachdb::blend {

namespace {
// Below this scaled distance a request is the example itself (parameters
// stored as doubles: equal parameters give exactly 0).
constexpr double kSameDistance = 1e-12;

class KnnBlend : public BlendMethod {
  public:
    MethodKind kind() const override { return MethodKind::kKnn; }
    KnnBlend(const ExampleSet& set, const BlendOptions& options) : set_(set), options_(options) {}
    BlendWeights weights(const ReachParams& request) const override {
        std::vector<std::size_t> index;
        std::vector<double> distance;
        set_.nearest(set_.scaled(request), std::size_t(options_.knn_k), index, distance);
        return inverse_distance_weights(index, distance, options_.knn_power);
    }
    std::size_t memory_bytes() const override { return set_.point_bytes(); }

  private:
    const ExampleSet& set_;
    BlendOptions options_;
};
}  // namespace

BlendWeights inverse_distance_weights(const std::vector<std::size_t>& index,
                                      const std::vector<double>& distance, double power) {
    BlendWeights w;
    if (!distance.empty() && distance.front() < kSameDistance) {
        w.examples = {index.front()};
        w.weights = {1.0};
        return w;
    }
    double sum = 0;
    for (std::size_t i = 0; i < index.size(); ++i) {
        const double v = std::pow(distance[i], -power);
        w.examples.push_back(index[i]);
        w.weights.push_back(v);
        sum += v;
    }
    for (double& v : w.weights) v /= sum;
    return w;
}

std::unique_ptr<BlendMethod> make_knn(const ExampleSet& set, const BlendOptions& options) {
    return std::make_unique<KnnBlend>(set, options);
}

}  // namespace reachdb::blend
