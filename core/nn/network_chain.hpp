#pragma once
// The chain of kNetworkCount networks (paper, Figure 1): network i maps
// keyframe i and the reach parameters to keyframe i + 1; evaluated in
// sequence, each output (quaternions renormalised) feeds the next network.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "core/nn/chain_dataset.hpp"

namespace reachdb::nn {

struct NetworkMetrics {
    double train_loss = NAN;       // normalised MSE of the last epoch, with dropout
    double validation_loss = NAN;  // normalised MSE of the kept (best) weights
    int best_epoch = -1;           // 0-based
    int epochs_run = 0;
    bool early_stopped = false;
};

// How a chain's weights are stored: float16 halves the file and, where the
// build has float16 loads (kFloat16Products), the memory and what a single
// motion reads; the chain computes in float32 either way, on the stored
// values.
enum class WeightPrecision : std::uint8_t { kFloat32, kFloat16 };
Result<WeightPrecision> parse_weight_precision(std::string_view text);
std::string_view weight_precision_name(WeightPrecision precision);

struct NetworkChain {
    std::vector<NetworkModel> networks;   // kNetworkCount
    std::vector<NetworkMetrics> metrics;  // one per network
    TrainParams params;                   // how the networks were trained
    DatasetIdentity dataset;              // on what
    WeightPrecision weights = WeightPrecision::kFloat32;

    // kNetworkCount networks of kInputDims inputs and kPoseDims outputs with
    // matching normalisers and finite parameters (reads every weight).
    Status validate() const;
    // The shapes only: cheap enough to run before every synthesis.
    Status validate_shape() const;
};

// Every weight rounded to the nearest float16 value (biases and normalisers
// kept): the chain a float16 model file holds, to the bit, and held as
// float16 where kFloat16Products (Layer::halves).
void round_weights(NetworkChain& chain, WeightPrecision precision);

// In place, every pose row of a #rows by kPoseDims block: unit quaternions with w >= 0.
void renormalize_quaternions(Eigen::Ref<MatrixRM> poses);

// Chained evaluation of a batch: starts is #motions by kPoseDims, conditions
// #motions by kConditionDims; keyframes becomes #motions by kKeyframeCount *
// kPoseDims with keyframe 0 = the start pose.
void run_chain(const NetworkChain& chain, const MatrixRM& starts, const MatrixRM& conditions,
               MatrixRM& keyframes);

// The same through any sequence of networks (the first ones of a chain in
// training) trained by `recipe` (its outputs and goal input): keyframes
// becomes #motions by (networks.size() + 1) * kPoseDims.
void run_networks(std::span<const NetworkModel> networks, const TrainParams& recipe,
                  const MatrixRM& starts, const MatrixRM& conditions, MatrixRM& keyframes);

}  // namespace reachdb::nn
