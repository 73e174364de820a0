#pragma once
// k-nearest-neighbour blending with inverse-distance weights (Shepard 1968):
// w_i = d_i^-p / sum_j d_j^-p over the k nearest examples in the scaled
// parameter space; an example at distance 0 gets the whole weight.
#include "core/blend/blend_method.hpp"

namespace reachdb::blend {

// Inverse-distance weights of the given examples and distances.
BlendWeights inverse_distance_weights(const std::vector<std::size_t>& index,
                                      const std::vector<double>& distance, double power);

std::unique_ptr<BlendMethod> make_knn(const ExampleSet& set, const BlendOptions& options);

}  // namespace reachdb::blend
