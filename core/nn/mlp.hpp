#pragma once
// A fully connected network (multi-layer perceptron) on Eigen: ELU on the
// hidden layers, linear output, inverted dropout during training. Matrices
// are batch-major (one sample per row), row-major float32, so a layer is one
// GEMM: Z = X W + b with W #inputs by #outputs.
// Architecture of the paper (Gaisbauer et al., section 2.2): 100 -> 800 ->
// 600 -> 91, ELU (Clevert et al. 2015), dropout 0.5 between layers.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "core/result.hpp"

namespace reachdb::nn {

using MatrixRM = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowVector = Eigen::Matrix<float, 1, Eigen::Dynamic>;
using HalfMatrixRM = Eigen::Matrix<Eigen::half, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Whether this build's products load float16 weights as fast as float32
// (F16C / AVX-512 conversions): then a chain of float16 weights keeps them
// as float16 in memory (Layer::halves); else they are widened at load.
#if defined(__F16C__) && defined(__AVX__)
inline constexpr bool kFloat16Products = true;
#else
inline constexpr bool kFloat16Products = false;
#endif

// Layer widths of the paper's networks, input first.
inline constexpr int kPaperLayerDims[] = {100, 800, 600, 91};

struct Layer {
    MatrixRM weights;  // #inputs by #outputs; empty when `halves` holds them
    RowVector bias;    // 1 by #outputs
    // The weights as float16 instead: an inference chain of float16 weights
    // where kFloat16Products (round_weights, a float16 model file), so a
    // product reads half the bytes. Training never sees one.
    HalfMatrixRM halves = {};

    long inputs() const { return halves.size() > 0 ? halves.rows() : weights.rows(); }
    long outputs() const { return halves.size() > 0 ? halves.cols() : weights.cols(); }
    // The weights as float32, widened (exactly) if held as float16.
    MatrixRM float_weights() const;
};

enum class WeightInit {
    kGlorotUniform,  // Keras' default (Glorot & Bengio 2010), what the paper used
    kHeNormal,       // He et al. 2015, scaled for ELU/ReLU-like units
};

struct Mlp {
    std::vector<Layer> layers;

    int input_dims() const { return layers.empty() ? 0 : int(layers.front().inputs()); }
    int output_dims() const { return layers.empty() ? 0 : int(layers.back().outputs()); }
    // Widths, input first: {100, 800, 600, 91} for the paper.
    std::vector<int> dims() const;
    long parameter_count() const;
    // A network of the same shape with every parameter zero (gradients, moments).
    Mlp zeros_like() const;
};

// A network with initialised weights and zero biases; dims has at least two entries.
Result<Mlp> make_mlp(std::span<const int> dims, WeightInit init, std::uint64_t seed);

// Inference: y = f(x), no dropout, in chunks of rows on the OpenMP threads.
// x is #samples by input_dims. A row's outputs do not depend on the other
// rows nor on the thread (affine_rows; docs/sweep.md, "Determinism");
// training's forward pass uses Eigen's threaded GEMM, whose last bits differ.
void mlp_forward(const Mlp& mlp, Eigen::Ref<const MatrixRM> x, MatrixRM& y);

// Hidden activations of mlp_forward, kept between calls so repeated inference
// (the chain's ten networks) does not allocate.
struct MlpBuffers {
    MatrixRM a, b;
};
void mlp_forward(const Mlp& mlp, const MatrixRM& x, MatrixRM& y, MlpBuffers& buffers);

// Everything a training step keeps between forward and backward.
struct MlpWorkspace {
    std::vector<MatrixRM>
        activations;              // [0] = input (after input dropout), [l] = output of layer l
    std::vector<MatrixRM> masks;  // dropout mask per activation (0 or 1/(1-rate)); empty if off
    MatrixRM delta, delta_next;   // backpropagated error, reused
    float hidden_rate = 0.0f;     // dropout rate of the last forward pass
};

struct DropoutParams {
    float input_rate = 0.0f;   // dropped fraction of the network inputs
    float hidden_rate = 0.0f;  // dropped fraction of each hidden layer's outputs
    std::uint64_t seed = 0;    // masks are a hash of (seed, layer, row, column)
};

// Training forward pass; the output is ws.activations.back().
void mlp_forward_train(const Mlp& mlp, const MatrixRM& x, const DropoutParams& dropout,
                       MlpWorkspace& ws);

// Gradients of a loss from its gradient d_output wrt the network output of
// the last mlp_forward_train. grads has the shape of mlp and is overwritten.
void mlp_backward(const Mlp& mlp, MlpWorkspace& ws, const MatrixRM& d_output, Mlp& grads);

}  // namespace reachdb::nn
