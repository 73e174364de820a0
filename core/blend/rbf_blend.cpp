#include "core/blend/rbf_blend.hpp"

#include <Eigen/QR>

namespace reachdb::blend {

namespace {
double phi(double r) { return r * r * r; }

class RbfBlend : public BlendMethod {
  public:
    MethodKind kind() const override { return MethodKind::kRbf; }
    RbfBlend(const ExampleSet& set, const BlendOptions& options) : set_(set), options_(options) {}
    BlendWeights weights(const ReachParams& request) const override {
        const ParamPoint q = set_.scaled(request);
        std::vector<std::size_t> index;
        std::vector<double> distance;
        set_.nearest(q, std::size_t(options_.rbf_k), index, distance);
        std::vector<ParamPoint, Eigen::aligned_allocator<ParamPoint>> points;
        for (std::size_t i : index) points.push_back(set_.point(i));
        BlendWeights w;
        w.examples = index;
        w.weights = rbf_weights(points, q);
        return w;
    }
    std::size_t memory_bytes() const override { return set_.point_bytes(); }

  private:
    const ExampleSet& set_;
    BlendOptions options_;
};
}  // namespace

std::vector<double> rbf_weights(
    const std::vector<ParamPoint, Eigen::aligned_allocator<ParamPoint>>& points,
    const ParamPoint& q) {
    const Eigen::Index n = Eigen::Index(points.size()), m = n + 1 + kParamAxes;
    // Centred on the request: the linear columns stay small, A better conditioned.
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, m);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(m);
    for (Eigen::Index i = 0; i < n; ++i) {
        const ParamPoint pi = points[std::size_t(i)] - q;
        for (Eigen::Index j = 0; j < n; ++j)
            a(i, j) = phi((points[std::size_t(i)] - points[std::size_t(j)]).norm());
        a(i, n) = a(n, i) = 1;
        for (int d = 0; d < kParamAxes; ++d) a(i, n + 1 + d) = a(n + 1 + d, i) = pi[d];
        b[i] = phi(pi.norm());
    }
    b[n] = 1;  // the request's linear part: 1 and (q - q) = 0
    const Eigen::VectorXd x = a.completeOrthogonalDecomposition().solve(b);
    return std::vector<double>(x.data(), x.data() + n);
}

std::unique_ptr<BlendMethod> make_rbf(const ExampleSet& set, const BlendOptions& options) {
    return std::make_unique<RbfBlend>(set, options);
}

}  // namespace reachdb::blend
