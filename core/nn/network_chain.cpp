#include "core/nn/network_chain.hpp"

#include <algorithm>
#include <cmath>

#include "core/text.hpp"

namespace reachdb::nn {

namespace {
// A network output quaternion shorter than this carries no direction; it
// becomes the identity rather than noise blown up by the division.
constexpr float kMinQuaternionNorm = 1e-6f;
// Rows a thread takes through the whole chain at once: 96 rows (8 of
// affine_rows' 12-row tiles) of the widest activation (800 floats) are
// 300 kB, within a core's L2 beside the weights' column tile, and a batch of
// 500 is 6 chunks, so a thread slowed by another process takes fewer of them
// (dynamic schedule).
constexpr long kChainChunkRows = 96;

bool finite(const Normalizer& n) { return n.mean.allFinite() && n.stddev.allFinite(); }
bool finite(const HalfMatrixRM& h) {
    return std::all_of(h.data(), h.data() + h.size(),
                       [](Eigen::half v) { return Eigen::numext::isfinite(v); });
}
}  // namespace

Status NetworkChain::validate() const {
    REACHDB_TRY(validate_shape());
    for (int i = 0; i < kNetworkCount; ++i) {
        const NetworkModel& m = networks[std::size_t(i)];
        for (const Layer& layer : m.mlp.layers)
            if (!layer.weights.allFinite() || !finite(layer.halves) || !layer.bias.allFinite())
                return Error{cat("network ", i, " has non-finite weights")};
        if (!finite(m.input_norm) || !finite(m.output_norm) ||
            (m.input_norm.stddev.array() <= 0).any() || (m.output_norm.stddev.array() <= 0).any())
            return Error{cat("network ", i, " normalisers are not finite and positive")};
    }
    return {};
}

Status NetworkChain::validate_shape() const {
    if (int(networks.size()) != kNetworkCount)
        return Error{
            cat("network chain has ", networks.size(), " networks: valid is ", kNetworkCount)};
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
            if (m.mlp.layers[l].outputs() != m.mlp.layers[l + 1].inputs())
                return Error{cat("network ", i, " layer ", l + 1, " has ",
                                 m.mlp.layers[l + 1].inputs(), " inputs after ",
                                 m.mlp.layers[l].outputs(), " outputs")};
        for (std::size_t l = 0; l < m.mlp.layers.size(); ++l)
            if (m.mlp.layers[l].bias.size() != m.mlp.layers[l].outputs())
                return Error{cat("network ", i, " layer ", l + 1, " has ",
                                 m.mlp.layers[l].bias.size(), " biases for ",
                                 m.mlp.layers[l].outputs(), " outputs")};
        if (m.input_norm.dims() != kInputDims || m.output_norm.dims() != kPoseDims ||
            m.input_norm.stddev.size() != kInputDims || m.output_norm.stddev.size() != kPoseDims)
            return Error{cat("network ", i, " normalisers have ", m.input_norm.dims(), " and ",
                             m.output_norm.dims(), " dims: valid is ", kInputDims, " and ",
                             kPoseDims)};
    }
    return {};
}

Result<WeightPrecision> parse_weight_precision(std::string_view text) {
    if (text == "float32") return WeightPrecision::kFloat32;
    if (text == "float16") return WeightPrecision::kFloat16;
    return Error{cat("weight precision '", text, "': valid is float32 or float16")};
}

std::string_view weight_precision_name(WeightPrecision precision) {
    return precision == WeightPrecision::kFloat16 ? "float16" : "float32";
}

void round_weights(NetworkChain& chain, WeightPrecision precision) {
    chain.weights = precision;
    if (precision == WeightPrecision::kFloat32) return;
    for (NetworkModel& m : chain.networks)
        for (Layer& l : m.mlp.layers) {
            if (l.halves.size() > 0) continue;  // float16 already
            if (kFloat16Products) {
                l.halves = l.weights.cast<Eigen::half>();  // to the nearest, as the file
                l.weights = MatrixRM();
            } else {
                l.weights = l.weights.unaryExpr([](float w) { return float(Eigen::half(w)); });
            }
        }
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
    run_networks(chain.networks, chain.params, starts, conditions, keyframes);
}

namespace {
// One thread's buffers through the chain, kept from network to network.
struct ChunkScratch {
    MatrixRM input, output, relative;
    MlpBuffers buffers;
};

// Rows r0 .. r0 + rows - 1 through every network: keyframes' columns of
// keyframe i + 1 from those of keyframe i.
void run_chunk(std::span<const NetworkModel> networks, const TrainParams& recipe,
               const MatrixRM& conditions, long r0, long rows, MatrixRM& keyframes,
               ChunkScratch& s) {
    for (std::size_t i = 0; i < networks.size(); ++i) {
        const NetworkModel& net = networks[i];
        const long from = long(i) * kPoseDims;
        // As predict: normalised inputs, raw outputs, in the same operations.
        const Eigen::Matrix<float, 1, kInputDims> inv = net.input_norm.stddev.cwiseInverse();
        s.input.resize(rows, kInputDims);
        s.input.leftCols(kPoseDims) =
            (keyframes.block(r0, from, rows, kPoseDims).array().rowwise() -
             net.input_norm.mean.head(kPoseDims).array())
                .rowwise() *
            inv.head<kPoseDims>().array();
        const bool from_palm = recipe.goal_input == GoalInput::kFromPalm;
        if (from_palm) {  // the raw input, its goal made relative to the pose's palm
            s.relative.resize(rows, kInputDims);
            s.relative << keyframes.block(r0, from, rows, kPoseDims),
                conditions.middleRows(r0, rows);
            goal_from_palm(s.relative);
        }
        const Eigen::Ref<const MatrixRM> condition =
            from_palm ? Eigen::Ref<const MatrixRM>(s.relative.rightCols(kConditionDims))
                      : Eigen::Ref<const MatrixRM>(conditions.middleRows(r0, rows));
        s.input.rightCols(kConditionDims) =
            (condition.array().rowwise() - net.input_norm.mean.tail(kConditionDims).array())
                .rowwise() *
            inv.tail<kConditionDims>().array();
        mlp_forward(net.mlp, s.input, s.output, s.buffers);
        net.output_norm.denormalize(s.output);
        if (recipe.outputs == TrainingOutputs::kChange)
            s.output += keyframes.block(r0, from, rows, kPoseDims);
        renormalize_quaternions(s.output);
        keyframes.block(r0, from + kPoseDims, rows, kPoseDims) = s.output;
    }
}
}  // namespace

void run_networks(std::span<const NetworkModel> networks, const TrainParams& recipe,
                  const MatrixRM& starts, const MatrixRM& conditions, MatrixRM& keyframes) {
    const long n = starts.rows();
    keyframes.resize(n, long(networks.size() + 1) * kPoseDims);
    keyframes.leftCols(kPoseDims) = starts;
    const long chunks = (n + kChainChunkRows - 1) / kChainChunkRows;
    if (chunks <= 1) {  // no OpenMP region: even on one thread it costs futex calls
        ChunkScratch s;
        run_chunk(networks, recipe, conditions, 0, n, keyframes, s);
        return;
    }
    // Chunks of rows, each through all ten networks by one thread: no barrier
    // between the 30 products and their ELU passes, and a chunk's activations
    // stay in cache from layer to layer.
#pragma omp parallel
    {
        ChunkScratch s;
#pragma omp for schedule(dynamic, 1)
        for (long c = 0; c < chunks; ++c) {
            const long r0 = c * kChainChunkRows;
            run_chunk(networks, recipe, conditions, r0, std::min(kChainChunkRows, n - r0),
                      keyframes, s);
        }
    }
}

}  // namespace reachdb::nn
