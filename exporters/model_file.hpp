#pragma once
// The network chain's files (docs/network.md, "Model file"): a trained model
// and a training checkpoint, both versioned little-endian binaries:
//   magic (8 bytes: "RDBNNMDL" model, "RDBNNCKP" checkpoint), u32 version,
//   u32 reserved (0), u64 payload size, payload, u64 FNV-1a 64 checksum of
//   everything before it.
// The model payload holds the layer widths, the training configuration, the
// dataset identity, then per network its validation metrics, input and
// output normalisation, weights and biases. Corrupt, truncated and
// mismatched files are refused with a message naming the file and the fault.
#include <filesystem>
#include <string>
#include <string_view>

#include "core/nn/chain_trainer.hpp"

namespace reachdb {

// Version 2 added the dataset's held-out rows (a split given by the caller),
// version 3 the training inputs (ground truth or chained), version 4 the
// training outputs (pose or change), the goal input (world or from the
// palm) and the hand loss weights, version 5 what the hand loss moves,
// version 6 the weights' precision (float32 or float16; biases and
// normalisers always float32), version 7 how many of the last networks the
// hand loss trained;
// older files still load (their split is the seeded one, their inputs the
// ground truth, their outputs whole poses from the world goal, trained on
// the pose MSE alone, a hand loss that moved the root and trained every
// network).
inline constexpr std::uint32_t kModelFileVersion = 7;
inline constexpr std::uint32_t kOldestModelFileVersion = 1;

std::string encode_model(const nn::NetworkChain& chain);
// `name` labels messages (the file path).
Result<nn::NetworkChain> decode_model(std::string_view bytes, std::string_view name);
Status save_model(const std::filesystem::path& path, const nn::NetworkChain& chain);
Result<nn::NetworkChain> load_model(const std::filesystem::path& path);

std::string encode_checkpoint(const nn::ChainTrainingState& state);
Result<nn::ChainTrainingState> decode_checkpoint(std::string_view bytes, std::string_view name);
Status save_checkpoint(const std::filesystem::path& path, const nn::ChainTrainingState& state);
Result<nn::ChainTrainingState> load_checkpoint(const std::filesystem::path& path);

}  // namespace reachdb
