#include "core/nn/chain_trainer.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>

#include "core/nn/random.hpp"
#include "core/text.hpp"

namespace reachdb::nn {

namespace {
constexpr std::uint64_t kNetworkStream = 0x4e45;
// Keyframe `network` of every motion as training sees it: the chain's
// prediction by the best weights of networks 0 .. network-1, exactly as
// synthesis computes it (run_networks). `poses` holds the prediction through
// `through` networks and is advanced one network at a time.
void advance_inputs(const ChainDataset& dataset, const ChainTrainingState& state, int network,
                    MatrixRM& poses, int& through) {
    if (through < 0) {
        poses = dataset.keyframes.leftCols(kPoseDims);
        through = 0;
    }
    MatrixRM steps;
    for (; through < network; ++through) {
        run_networks(std::span(&state.networks[std::size_t(through)].best, 1), state.params, poses,
                     dataset.conditions, steps);
        poses = steps.rightCols(kPoseDims);
    }
}

std::string hex(std::uint64_t v) {
    std::ostringstream out;
    out << "0x" << std::hex << std::setw(16) << std::setfill('0') << v;
    return out.str();
}
}  // namespace

std::uint64_t network_seed(std::uint64_t seed, int network) {
    return hash_combine(seed, kNetworkStream, std::uint64_t(network));
}

Result<ChainTrainingState> start_chain_training(const ChainDataset& dataset,
                                                const TrainParams& params, std::string label) {
    REACHDB_TRY(params.validate());
    if (dataset.size() < 2)
        return Error{cat("dataset has ", dataset.size(),
                         " motions: valid is at least 2 (training and validation)")};
    const DataSplit split = split_dataset(dataset.size(), params.validation_fraction, params.seed);
    ChainTrainingState s;
    s.params = params;
    s.dataset = {dataset_hash(dataset),         dataset.size(),   long(split.training.size()),
                 long(split.validation.size()), std::move(label), {}};
    return s;
}

Result<ChainTrainingState> start_chain_training(const ChainDataset& dataset,
                                                const TrainParams& params, std::string label,
                                                const DataSplit& split) {
    REACHDB_TRY(params.validate());
    REACHDB_ASSIGN_OR_RETURN(auto checked, explicit_split(dataset.size(), split.validation));
    if (checked.training != split.training)
        return Error{cat("split has ", split.training.size(), " training and ",
                         split.validation.size(), " validation rows of ", dataset.size(),
                         ": valid is every other row in training")};
    ChainTrainingState s;
    s.params = params;
    s.dataset = {dataset_hash(dataset),         dataset.size(),   long(split.training.size()),
                 long(split.validation.size()), std::move(label), split.validation};
    return s;
}

DataSplit training_split(const DatasetIdentity& dataset, const TrainParams& params) {
    if (dataset.validation_rows.empty())
        return split_dataset(dataset.motions, params.validation_fraction, params.seed);
    auto split = explicit_split(dataset.motions, dataset.validation_rows);
    return split ? std::move(*split) : DataSplit{};
}

Status train_chain(const ChainDataset& dataset, ChainTrainingState& state,
                   const ChainProgressFn& progress) {
    REACHDB_TRY(state.params.validate());
    const std::uint64_t hash = dataset_hash(dataset);
    if (hash != state.dataset.hash || dataset.size() != state.dataset.motions)
        return Error{cat("dataset (", dataset.size(), " motions, hash ", hex(hash),
                         ") is not the one training started on (", state.dataset.motions,
                         " motions, hash ", hex(state.dataset.hash), ")")};
    const TrainParams& p = state.params;
    const DataSplit split = training_split(state.dataset, p);
    if (split.validation.empty())
        return Error{cat("the stored split of ", state.dataset.motions, " motions is invalid")};
    double seconds = 0;
    int epochs_run = 0;
    MatrixRM chained_poses;
    int chained_through = -1;
    while (!state.done()) {
        const int i = state.current;
        const bool chained = p.inputs == TrainingInputs::kChained;
        if (chained) advance_inputs(dataset, state, i, chained_poses, chained_through);
        const MatrixRM* inputs = chained ? &chained_poses : nullptr;
        TrainParams network_params = p;
        network_params.hand_loss = p.hand_loss.for_network(i);
        const SupervisedSet train = recipe_set(dataset, i, split.training, network_params, inputs);
        const SupervisedSet validation =
            recipe_set(dataset, i, split.validation, network_params, inputs);
        const std::uint64_t seed = network_seed(p.seed, i);
        if (int(state.networks.size()) <= i) {
            REACHDB_ASSIGN_OR_RETURN(auto fresh, start_training(train, network_params, seed));
            state.networks.push_back(std::move(fresh));
        }
        TrainerState& ts = state.networks[std::size_t(i)];
        NetworkTrainer trainer(train, validation, network_params, seed, ts);
        while (!ts.finished) {
            ChainProgress report;
            report.network = i;
            report.epoch = trainer.run_epoch();
            seconds += report.epoch.seconds;
            ++epochs_run;
            if (ts.finished) ++state.current;
            const int remaining =
                (ts.finished ? 0 : p.epochs - ts.epochs_done) +
                (kNetworkCount - state.current - (ts.finished ? 0 : 1)) * p.epochs;
            report.eta_s = seconds / epochs_run * remaining;
            if (progress && !progress(report)) return {};
        }
    }
    return {};
}

std::string format_progress(const ChainProgress& p, int epochs) {
    std::ostringstream out;
    out << "network " << p.network + 1 << "/" << kNetworkCount << " epoch " << p.epoch.epoch << "/"
        << epochs << ": loss " << std::setprecision(4) << p.epoch.record.train_loss
        << ", validation " << p.epoch.record.validation_loss << (p.epoch.improved ? " (best)" : "")
        << ", " << std::fixed << std::setprecision(0) << p.epoch.samples_per_s
        << " samples/s, ETA ";
    const long s = std::lround(p.eta_s);
    if (s >= 3600)
        out << s / 3600 << "h" << std::setw(2) << std::setfill('0') << (s % 3600) / 60 << "m";
    else if (s >= 60)
        out << s / 60 << "m" << std::setw(2) << std::setfill('0') << s % 60 << "s";
    else
        out << s << "s";
    return out.str();
}

Result<NetworkChain> finish_chain(const ChainTrainingState& state) {
    if (!state.done() || int(state.networks.size()) != kNetworkCount)
        return Error{cat("chain training is at network ", state.current, " of ", kNetworkCount,
                         ": valid is a finished training")};
    NetworkChain chain;
    chain.params = state.params;
    chain.dataset = state.dataset;
    for (const TrainerState& ts : state.networks) {
        chain.networks.push_back(ts.best);
        NetworkMetrics m;
        m.train_loss = ts.history.empty() ? NAN : ts.history.back().train_loss;
        m.validation_loss = ts.best_validation_loss;
        m.best_epoch = ts.best_epoch;
        m.epochs_run = ts.epochs_done;
        m.early_stopped = ts.early_stopped;
        chain.metrics.push_back(m);
    }
    REACHDB_TRY(chain.validate());
    return chain;
}

}  // namespace reachdb::nn
