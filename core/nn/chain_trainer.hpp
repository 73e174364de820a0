#pragma once
// Training all kNetworkCount networks of the chain from ground-truth
// motions, one after the other, with progress after every epoch and a state
// that can be checkpointed after any epoch and resumed.
#include <functional>

#include "core/nn/network_chain.hpp"

namespace reachdb::nn {

struct ChainTrainingState {
    TrainParams params;
    DatasetIdentity dataset;
    int current = 0;                     // network in training; kNetworkCount when done
    std::vector<TrainerState> networks;  // those started, index = network
    bool done() const { return current >= kNetworkCount; }
};

struct ChainProgress {
    int network = 0;  // 0-based, of kNetworkCount
    EpochReport epoch;
    double eta_s =
        0;  // all remaining epochs at this run's mean epoch time (early stops shorten it)
};

// Called after every epoch; the state passed to train_chain is consistent at
// that point (save it to checkpoint). Return false to stop after this epoch.
using ChainProgressFn = std::function<bool(const ChainProgress&)>;

Result<ChainTrainingState> start_chain_training(const ChainDataset& dataset,
                                                const TrainParams& params, std::string label);
// With the caller's split (e.g. the library's validation flags) instead of
// the seeded one; params.validation_fraction is then unused. The held-out
// rows are kept in the dataset identity, so the model knows its split.
Result<ChainTrainingState> start_chain_training(const ChainDataset& dataset,
                                                const TrainParams& params, std::string label,
                                                const DataSplit& split);

// The split training used: the stored validation rows when given, else the
// seeded split of the configuration.
DataSplit training_split(const DatasetIdentity& dataset, const TrainParams& params);

// Trains from where state is until done or the callback says stop. Fails if
// the dataset is not the one the state was started on.
Status train_chain(const ChainDataset& dataset, ChainTrainingState& state,
                   const ChainProgressFn& progress);

// The trained chain (best weights of every network); fails unless done.
Result<NetworkChain> finish_chain(const ChainTrainingState& state);

// One line for a terminal: "network 3/10 epoch 12/100: loss 0.0123,
// validation 0.0150 (best), 35000 samples/s, ETA 1h23m".
std::string format_progress(const ChainProgress& progress, int epochs);

// The seed of network i's initialisation, shuffles and dropout.
std::uint64_t network_seed(std::uint64_t seed, int network);

}  // namespace reachdb::nn
