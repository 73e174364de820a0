#pragma once
// Training data of the network chain, built from ground-truth Motion
// records: per motion its 11 keyframes and its reach parameters. Network i
// maps (keyframe i, parameters) to keyframe i + 1 (paper, section 2.2).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/motion.hpp"
#include "core/nn/trainer.hpp"

namespace reachdb::nn {

// The reach parameters in a network input: height, speed, goal position,
// goal rotation (w, x, y, z), in core/pose.hpp's pack_network_input order.
inline constexpr int kConditionDims = kInputDims - kPoseDims;  // 9

struct ChainDataset {
    MatrixRM keyframes;   // #motions by kKeyframeCount * kPoseDims, keyframe k at columns k*91
    MatrixRM conditions;  // #motions by kConditionDims
    long size() const { return keyframes.rows(); }
};

// Fails on a motion without kKeyframeCount keyframes or with invalid parameters.
Result<ChainDataset> make_chain_dataset(std::span<const Motion> motions);

// The parameters of a motion as they enter a network.
RowVector condition_row(const ReachParams& params);

// Which data a model was trained on.
struct DatasetIdentity {
    std::uint64_t hash = 0;  // FNV-1a 64 of the dataset's float bytes
    long motions = 0;
    long training_motions = 0;
    long validation_motions = 0;
    std::string label;  // free text from the caller, e.g. the database and its query
    // The held-out rows (sorted) when the caller gave the split, e.g. the
    // library's own validation flags; empty: the seeded split_dataset of the
    // training configuration.
    std::vector<long> validation_rows;
};

std::uint64_t dataset_hash(const ChainDataset& dataset);

// A seeded split of motion rows; every network uses the same split so the
// chained evaluation runs on motions no network saw.
struct DataSplit {
    std::vector<long> training, validation;
};
DataSplit split_dataset(long count, double validation_fraction, std::uint64_t seed);

// The split of a dataset of `count` rows whose validation rows are given
// (sorted, unique, in range, at least one row on each side); the training
// rows are all the others.
Result<DataSplit> explicit_split(long count, std::vector<long> validation_rows);

// Inputs (keyframe i, parameters) and targets (keyframe i + 1) of network i for some motions.
SupervisedSet network_set(const ChainDataset& dataset, int network, std::span<const long> rows);
// The same with the input poses taken from input_poses (#motions by
// kPoseDims, e.g. the chain's own prediction of keyframe `network`).
SupervisedSet network_set(const ChainDataset& dataset, int network, std::span<const long> rows,
                          const MatrixRM& input_poses);

// Network i's set as `recipe` trains it: network_set (input_poses null: the
// true keyframe i), the goal made relative to the input's palm
// (GoalInput::kFromPalm) and targets as their change from the input pose
// (TrainingOutputs::kChange).
SupervisedSet recipe_set(const ChainDataset& dataset, int network, std::span<const long> rows,
                         const TrainParams& recipe, const MatrixRM* input_poses = nullptr);

// The normalisers of every network that the data fixes before any training,
// fitted on the training rows as start_training fits them: all of them with
// ground-truth inputs; with chained inputs network 0's input (its start pose
// is exact) and, for pose outputs, every target's. The others depend on the
// trained predecessors' predictions: their means and deviations are NaN.
struct DataNormalizers {
    std::vector<Normalizer> inputs;   // kNetworkCount, kInputDims each
    std::vector<Normalizer> targets;  // kNetworkCount, kPoseDims each
};
DataNormalizers data_normalizers(const ChainDataset& dataset, const DataSplit& split,
                                 const TrainParams& recipe);

}  // namespace reachdb::nn
