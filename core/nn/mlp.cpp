#include "core/nn/mlp.hpp"

#include <algorithm>
#include <cmath>

#include "core/nn/affine.hpp"
#include "core/nn/block_product.hpp"
#include "core/nn/random.hpp"
#include "core/text.hpp"

namespace reachdb::nn {

namespace {
// Below this many elements an elementwise pass is not worth waking threads for.
constexpr long kParallelMinElements = 1 << 14;
// Rows a thread takes through a whole network at once (mlp_forward on many
// rows): as the chain's chunks (network_chain.cpp), the widest activation
// of 96 rows stays in L2. One buffer for 4,096 validation rows was 13 MB,
// mapped anew and page-faulted on every call: 18 % of an epoch (perf).
constexpr long kForwardChunkRows = 96;

// ELU with alpha = 1 (Clevert et al. 2015): z for z > 0, exp(z) - 1 otherwise,
// written max(z, 0) + (exp(min(z, 0)) - 1) so it vectorises: Eigen 3.4 has no
// packet select, and the select form called the scalar expf per element (a
// third of the chain's time, perf). Every element goes through the same
// 16-float packet code, tail included, so a value does not depend on its
// position in the buffer (batch independence, docs/sweep.md).
constexpr long kEluBlock = 16;
using EluBlock = Eigen::Array<float, kEluBlock, 1>;

void elu_block(EluBlock& z) { z = z.max(0.0f) + (z.min(0.0f).exp() - 1.0f); }

// `count` blocks of kEluBlock floats from p, in place.
void elu_blocks(float* p, long count) {
    for (long b = 0; b < count; ++b) {
        EluBlock block = Eigen::Map<const EluBlock>(p + b * kEluBlock);
        elu_block(block);
        Eigen::Map<EluBlock>(p + b * kEluBlock) = block;
    }
}

// On the OpenMP threads if `threaded` and the pass is large; inference runs
// on the calling thread (mlp_forward; the chain shares its chunks instead).
void elu_inplace(MatrixRM& z, bool threaded) {
    float* p = z.data();
    const long n = z.size(), whole = n / kEluBlock;
    // Not `parallel for if (...)`: a region that runs on one thread still
    // enters the OpenMP runtime, two futex calls each (strace), 20 per motion.
    if (threaded && n >= kParallelMinElements) {
#pragma omp parallel for schedule(static)
        for (long b = 0; b < whole; ++b) elu_blocks(p + b * kEluBlock, 1);
    } else {
        elu_blocks(p, whole);
    }
    if (const long rest = n - whole * kEluBlock; rest > 0) {
        EluBlock block = EluBlock::Zero();
        block.head(rest) = Eigen::Map<const Eigen::ArrayXf>(p + whole * kEluBlock, rest);
        elu_block(block);
        Eigen::Map<Eigen::ArrayXf>(p + whole * kEluBlock, rest) = block.head(rest);
    }
}

// z = x W + b (ELU'd if hidden).
void layer_forward(const Layer& layer, const MatrixRM& x, bool hidden, MatrixRM& z) {
    assert(layer.halves.size() == 0);  // training holds float32 (Layer::halves)
    block_product(x, layer.weights, Transpose::kNone, z, &layer.bias);
    if (hidden) elu_inplace(z, true);
}

// delta *= elu'(z), written with the activation h = elu(z) = a * inv_scale (a is h after
// inverted dropout, inv_scale = 1 - rate): 1 where h > 0, h + 1 otherwise.
void mul_elu_derivative(MatrixRM& delta, const MatrixRM& a, float inv_scale) {
    const long rows = delta.rows();
#pragma omp parallel for schedule(static) if (delta.size() >= kParallelMinElements)
    for (long r = 0; r < rows; ++r) {
        auto ar = a.row(r).array();
        delta.row(r).array() *= (ar > 0.0f).select(1.0f, ar * inv_scale + 1.0f);
    }
}

// Inverted dropout: kept units scaled by 1/(1 - rate) so inference needs no scaling.
void make_mask(MatrixRM& mask, long rows, long cols, float rate, std::uint64_t seed,
               std::uint64_t stream) {
    mask.resize(rows, cols);
    const float keep_scale = 1.0f / (1.0f - rate);
#pragma omp parallel for schedule(static) if (rows * cols >= kParallelMinElements)
    for (long r = 0; r < rows; ++r)
        for (long c = 0; c < cols; ++c) {
            const float u = uniform_float(hash_combine(seed, stream, std::uint64_t(r * cols + c)));
            mask(r, c) = u < rate ? 0.0f : keep_scale;
        }
}
}  // namespace

MatrixRM Layer::float_weights() const {
    return halves.size() > 0 ? MatrixRM(halves.cast<float>()) : weights;
}

std::vector<int> Mlp::dims() const {
    std::vector<int> d;
    if (layers.empty()) return d;
    d.push_back(input_dims());
    for (const Layer& l : layers) d.push_back(int(l.outputs()));
    return d;
}

long Mlp::parameter_count() const {
    long n = 0;
    for (const Layer& l : layers) n += l.inputs() * l.outputs() + l.bias.size();
    return n;
}

Mlp Mlp::zeros_like() const {
    Mlp z;
    for (const Layer& l : layers)
        z.layers.push_back(
            {MatrixRM::Zero(l.inputs(), l.outputs()), RowVector::Zero(l.bias.size())});
    return z;
}

Result<Mlp> make_mlp(std::span<const int> dims, WeightInit init, std::uint64_t seed) {
    if (dims.size() < 2)
        return Error{cat("network has ", dims.size(), " layer widths: valid is at least 2")};
    for (int d : dims)
        if (d < 1) return Error{cat("network layer width ", d, ": valid is at least 1")};
    Mlp mlp;
    Rng rng(seed, /*stream=*/0x1417);
    for (std::size_t l = 0; l + 1 < dims.size(); ++l) {
        const int in = dims[l], out = dims[l + 1];
        Layer layer{MatrixRM(in, out), RowVector::Zero(out)};
        if (init == WeightInit::kGlorotUniform) {
            const double limit = std::sqrt(6.0 / double(in + out));
            for (long i = 0; i < layer.weights.size(); ++i)
                layer.weights.data()[i] = float((2.0 * rng.uniform() - 1.0) * limit);
        } else {
            const double stddev = std::sqrt(2.0 / double(in));
            for (long i = 0; i < layer.weights.size(); ++i)
                layer.weights.data()[i] = float(rng.normal() * stddev);
        }
        mlp.layers.push_back(std::move(layer));
    }
    return mlp;
}

void mlp_forward(const Mlp& mlp, const MatrixRM& x, MatrixRM& y, MlpBuffers& buffers) {
    const std::size_t n_layers = mlp.layers.size();
    if (n_layers == 0) {
        y = x;
        return;
    }
    if (&x == &y) {  // the last layer writes y while reading its input
        const MatrixRM copy = x;
        mlp_forward(mlp, copy, y, buffers);
        return;
    }
    const MatrixRM* a = &x;
    for (std::size_t l = 0; l < n_layers; ++l) {
        const bool last = l + 1 == n_layers;
        MatrixRM& z = last ? y : (l % 2 == 0 ? buffers.a : buffers.b);
        const Layer& layer = mlp.layers[l];
        if (layer.halves.size() > 0)
            affine_rows(*a, layer.halves, layer.bias, z);
        else
            affine_rows(*a, layer.weights, layer.bias, z);
        if (!last) elu_inplace(z, false);
        a = &z;
    }
}

void mlp_forward(const Mlp& mlp, Eigen::Ref<const MatrixRM> x, MatrixRM& y) {
    const long n = x.rows();
    if (mlp.layers.empty()) {
        y = x;
        return;
    }
    y.resize(n, mlp.output_dims());
    const long chunks = (n + kForwardChunkRows - 1) / kForwardChunkRows;
#pragma omp parallel if (chunks > 1)
    {
        MlpBuffers buffers;  // each thread's, kept from chunk to chunk
        MatrixRM in, out;
#pragma omp for schedule(dynamic, 1)
        for (long c = 0; c < chunks; ++c) {
            const long r0 = c * kForwardChunkRows, rows = std::min(kForwardChunkRows, n - r0);
            in = x.middleRows(r0, rows);
            mlp_forward(mlp, in, out, buffers);
            y.middleRows(r0, rows) = out;
        }
    }
}

void mlp_forward_train(const Mlp& mlp, const MatrixRM& x, const DropoutParams& dropout,
                       MlpWorkspace& ws) {
    const std::size_t n_layers = mlp.layers.size();
    ws.activations.resize(n_layers + 1);
    ws.masks.resize(n_layers);  // masks[l] applies to the input of layer l
    ws.activations[0] = x;
    ws.hidden_rate = dropout.hidden_rate;
    if (dropout.input_rate > 0) {
        make_mask(ws.masks[0], x.rows(), x.cols(), dropout.input_rate, dropout.seed, 0);
        ws.activations[0].array() *= ws.masks[0].array();
    } else {
        ws.masks[0].resize(0, 0);
    }
    for (std::size_t l = 0; l < n_layers; ++l) {
        const Layer& layer = mlp.layers[l];
        MatrixRM& z = ws.activations[l + 1];
        layer_forward(layer, ws.activations[l], l + 1 < n_layers, z);
        if (l + 1 == n_layers) break;
        MatrixRM& mask = ws.masks[l + 1];
        if (dropout.hidden_rate > 0) {
            make_mask(mask, z.rows(), z.cols(), dropout.hidden_rate, dropout.seed, l + 1);
            // Kept units carry h / (1 - rate) > 0 iff h > 0, so the ELU derivative can be
            // recovered from the dropped activation where it matters (mask != 0).
            z.array() *= mask.array();
        } else {
            mask.resize(0, 0);
        }
    }
}

void mlp_backward(const Mlp& mlp, MlpWorkspace& ws, const MatrixRM& d_output, Mlp& grads) {
    const std::size_t n_layers = mlp.layers.size();
    ws.delta = d_output;  // dL/dZ of the linear output layer
    for (std::size_t l = n_layers; l-- > 0;) {
        const MatrixRM& a = ws.activations[l];
        block_product(a, ws.delta, Transpose::kA, grads.layers[l].weights);
        grads.layers[l].bias = ws.delta.colwise().sum();
        if (l == 0) break;
        block_product(ws.delta, mlp.layers[l].weights, Transpose::kB, ws.delta_next);
        const MatrixRM& mask = ws.masks[l];
        // a = h * m with m in {0, 1/(1-rate)}: dL/dh = dL/da * m, and h = a (1 - rate) where
        // the unit is kept (dropped units already have zero error).
        if (mask.size() > 0) ws.delta_next.array() *= mask.array();
        mul_elu_derivative(ws.delta_next, a, 1.0f - ws.hidden_rate);
        ws.delta.swap(ws.delta_next);
    }
}

}  // namespace reachdb::nn
