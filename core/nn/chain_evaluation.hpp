#pragma once
// Accuracy of the chain on ground-truth motions: the mean squared error of
// the 91-float output vector (the paper reports 0.0002 on 60,000 validation
// motions, section 2.3), per network and overall, two ways:
//  - teacher-forced: each network fed the ground-truth keyframe i;
//  - chained: each network fed the previous network's output, as in synthesis;
// and in two units: raw (pose units: metres, quaternion components) and
// normalised (divided by each output's training standard deviation: of the
// pose, or of its change for TrainingOutputs::kChange).
#include <span>
#include <vector>

#include "core/nn/network_chain.hpp"

namespace reachdb::nn {

struct ChainAccuracy {
    long motions = 0;
    // Per network, kNetworkCount entries.
    std::vector<double> teacher_forced_raw, teacher_forced_normalized;
    std::vector<double> chained_raw, chained_normalized;
    // Means over the networks (= over all output vectors).
    double teacher_forced_raw_mean = NAN, teacher_forced_normalized_mean = NAN;
    double chained_raw_mean = NAN, chained_normalized_mean = NAN;
};

// The validation motions of the dataset the chain was trained on (the same
// seeded split); fails when the dataset is not that one (hash or size differ).
Result<std::vector<long>> validation_rows(const NetworkChain& chain, const ChainDataset& dataset);

// The rows of a dataset the chain never trained on. The model knows its
// training data by content (DatasetIdentity: the hash of its rows), not by
// file name: a dataset that begins with those rows is the library it was
// trained on (the same file, or one grown since, or a copy), and gives the
// model's validation split plus the rows added after training; any other
// dataset is a library the model never saw, held out whole.
struct HeldOut {
    std::vector<long> rows;
    bool trained_here = false;  // the dataset begins with the model's own
};
HeldOut held_out_rows(const NetworkChain& chain, const ChainDataset& dataset);

// On the given motion rows of the dataset (e.g. the validation split).
ChainAccuracy evaluate_accuracy(const NetworkChain& chain, const ChainDataset& dataset,
                                std::span<const long> rows);

// MSE of predicting every output as the training mean (the trivial
// baseline), in the same units: raw per network and overall. For a chain of
// change outputs the mean change is added to the true keyframe i (the
// normalised units are then those of the change).
ChainAccuracy evaluate_mean_baseline(const NetworkChain& chain, const ChainDataset& dataset,
                                     std::span<const long> rows);

}  // namespace reachdb::nn
