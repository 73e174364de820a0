#include "core/nn/network_chain.hpp"

#include <cmath>

#include "core/text.hpp"

namespace reachdb::nn {

namespace {
// A network output quaternion shorter than this carries no direction; it
// becomes the identity rather than noise blown up by the division.
constexpr float kMinQuaternionNorm = 1e-6f;

bool finite(const Normalizer& n) { return n.mean.allFinite() && n.stddev.allFinite(); }
}  // namespace

Status NetworkChain::validate() const {
    REACHDB_TRY(validate_shape());
    for (int i = 0; i < kNetworkCount; ++i) {
        const NetworkModel& m = networks[std::size_t(i)];
        for (const Layer& layer : m.mlp.layers)
            if (!layer.weights.allFinite() || !layer.bias.allFinite())
                return Error{cat("network ", i, " has non-finite weights")};
        if (!finite(m.input_norm) || !finite(m.output_norm) ||
            (m.input_norm.stddev.array() <= 0).any() || (m.output_norm.stddev.array() <= 0).any())
            return Error{cat("network ", i, " normalisers are not finite and positive")};
    }
    return {};
}

Status NetworkChain::validate_shape() const {
    if (int(networks.size()) != kNetworkCount)
        return Error{cat("network chain has ", networks.size(), " networks: valid is ",
                         kNetworkCount)};
    if (metrics.size() != networks.size())
        return Error{cat("network chain has ", metrics.size(), " metric records for ",
                         networks.size(), " networks")};
    for (int i = 0; i < kNetworkCount; ++i) {
        const NetworkModel& m = networks[std::size_t(i)];
        if (m.mlp.input_dims() != kInputDims || m.mlp.output_dims() != kPoseDims)
            return Error{cat("network ", i, " maps ", m.mlp.input_dims(), " inputs to ",
                             m.mlp.output_dims(), " outputs: valid is ", kInputDims, " to ",
                             kPoseDims)};
        for (std::size_t l = 0; l + 1 < m.mlp.layers.size(); ++l)
            if (m.mlp.layers[l].weights.cols() != m.mlp.layers[l + 1].weights.rows())
                return Error{cat("network ", i, " layer ", l + 1, " has ",
                                 m.mlp.layers[l + 1].weights.rows(), " inputs after ",
                                 m.mlp.layers[l].weights.cols(), " outputs")};
        for (std::size_t l = 0; l < m.mlp.layers.size(); ++l)
            if (m.mlp.layers[l].bias.size() != m.mlp.layers[l].weights.cols())
                return Error{cat("network ", i, " layer ", l + 1, " has ",
                                 m.mlp.layers[l].bias.size(), " biases for ",
                                 m.mlp.layers[l].weights.cols(), " outputs")};
        if (m.input_norm.dims() != kInputDims || m.output_norm.dims() != kPoseDims ||
            m.input_norm.stddev.size() != kInputDims || m.output_norm.stddev.size() != kPoseDims)
            return Error{cat("network ", i, " normalisers have ", m.input_norm.dims(), " and ",
                             m.output_norm.dims(), " dims: valid is ", kInputDims, " and ",
                             kPoseDims)};
    }
    return {};
}

void renormalize_quaternions(Eigen::Ref<MatrixRM> poses) {
    for (long r = 0; r < poses.rows(); ++r)
        for (int j = 0; j < kJointCount; ++j) {
            auto q = poses.row(r).segment<4>(joint_quat_index(j));
            const float norm = q.norm();
            if (!(norm >= kMinQuaternionNorm)) {
                q << 1, 0, 0, 0;
                continue;
            }
            q /= (q[0] < 0 ? -norm : norm);
        }
}

void run_chain(const NetworkChain& chain, const MatrixRM& starts, const MatrixRM& conditions,
               MatrixRM& keyframes) {
    const long n = starts.rows();
    keyframes.resize(n, kKeyframeCount * kPoseDims);
    keyframes.leftCols(kPoseDims) = starts;
    MatrixRM input(n, kInputDims), output;
    input.rightCols(kConditionDims) = conditions;
    for (int i = 0; i < kNetworkCount; ++i) {
        input.leftCols(kPoseDims) = keyframes.middleCols(i * kPoseDims, kPoseDims);
        predict(chain.networks[std::size_t(i)], input, output);
        renormalize_quaternions(output);
        keyframes.middleCols((i + 1) * kPoseDims, kPoseDims) = output;
    }
}

}  // namespace reachdb::nn
