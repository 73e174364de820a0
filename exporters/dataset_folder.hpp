#pragma once
// The chain's training data as a folder that PyTorch reads without reachdb
// (`reachdb dataset`, docs/pytorch.md): NumPy .npy arrays (the keyframes,
// the reach parameters, the split, the normalisers the data fixes) and
// dataset.json, the header that says what each array and column is, which
// data it is (the dataset hash a model file stores) and which `reachdb
// train` options it matches. Published through a StagedFolder: all files
// or none, dataset.json last.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/nn/chain_dataset.hpp"

namespace reachdb {

inline constexpr int kDatasetFolderVersion = 1;
inline constexpr const char* kDatasetHeaderName = "dataset.json";

struct DatasetFolder {
    const nn::ChainDataset* dataset = nullptr;
    nn::DataSplit split;
    std::vector<std::int64_t> motion_ids;  // the library's id of each row
    nn::TrainParams recipe;                // its inputs, outputs and goal input
    std::string label;                     // the DatasetIdentity label a model stores
    // Merged into the header as given: where the data came from (library,
    // train_options, data_sha256), from the caller that knows the library.
    nlohmann::json source = nlohmann::json::object();
};

// The header's JSON (without `source`'s keys) for the folder's arrays.
nlohmann::json dataset_header(const DatasetFolder& folder);

// Writes every file into `destination` (created when missing); refuses when
// it already holds one of them unless `replace`.
Status write_dataset_folder(const std::filesystem::path& destination, const DatasetFolder& folder,
                            bool replace);

}  // namespace reachdb
