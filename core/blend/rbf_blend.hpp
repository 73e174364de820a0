#pragma once
// Radial basis function interpolation with a linear term (Rose, Cohen &
// Bodenheimer 1998, "Verbs and Adverbs"): f(p) = sum_i r_i phi(|p - p_i|) +
// a0 + a . p, phi(r) = r^3 (the polyharmonic cubic, conditionally positive
// definite of order 2, so the linear term makes the system solvable), in
// the scaled parameter space. Blending needs the cardinal weights of each
// example, w(p) = the first n entries of A^-1 [phi(|p - p_i|); 1; p] with A
// the symmetric interpolation matrix [Phi P; P^T 0]: f(p) = sum_i w_i(p) y_i
// for any data y, sum_i w_i = 1 (constants are reproduced), w(p_i) = e_i.
//
// Fitted on the rbf_k nearest examples of each request, not on the whole
// library: the global system is n + 10 square (a 78,000-motion library would
// need a 49 GB dense matrix and O(n^3) work), and with cubic kernels distant
// examples carry little of a local blend anyway. A local fit costs one
// (k + 10)^2 solve per request.
#include "core/blend/blend_method.hpp"

namespace reachdb::blend {

// The cardinal weights at q of the examples at `points` (scaled), by a
// complete orthogonal decomposition: an axis constant over the points makes
// A singular, and the minimum-norm solution of the consistent system is
// still an interpolant.
std::vector<double> rbf_weights(
    const std::vector<ParamPoint, Eigen::aligned_allocator<ParamPoint>>& points,
    const ParamPoint& q);

std::unique_ptr<BlendMethod> make_rbf(const ExampleSet& set, const BlendOptions& options);

}  // namespace reachdb::blend
