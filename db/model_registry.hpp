#pragma once
// A trained network chain as the library records it (the models table):
// named after its file, identified by the SHA-256 of the file's bytes, with
// its training configuration and validation metrics as JSON. Network
// motions refer to the row, so a library says which weights made each clip.
#include <filesystem>
#include <string>

#include "core/nn/network_chain.hpp"
#include "db/catalog.hpp"

namespace reachdb::db {

// {"hidden": [800, 600], "epochs": 100, "batch": 128, "optimizer": "sgd", ...,
//  "dataset": {"hash": "…", "motions": N, ...}}
std::string training_config_json(const nn::NetworkChain& chain);
// {"networks": [{"train_loss": …, "validation_loss": …, "best_epoch": …}, …]}
std::string validation_metrics_json(const nn::NetworkChain& chain);

// The id of the models row of the file at model_path (decoded as `chain`),
// added when the library does not have it yet. `name` defaults to the file
// name without its extension.
Result<int64_t> register_model(Library& library, const std::filesystem::path& model_path,
                               const nn::NetworkChain& chain, std::string name = {});

}  // namespace reachdb::db
