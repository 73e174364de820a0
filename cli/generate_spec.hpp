#pragma once
// What `reachdb generate` makes, from its options: count, seed, shard and the
// sampling and generation options, checked, and their canonical JSON (the
// sweep's config; with the shard, the resumable job's key).
#include <cstdint>
#include <string>

#include "cli/shard_option.hpp"
#include "core/generate/batch.hpp"

namespace reachdb::cli {

// count * kMaxShards must fit in 64 bits (the shard bounds).
inline constexpr std::uint64_t kMaxGenerateCount = 1'000'000'000'000;
static_assert(kMaxGenerateCount <= UINT64_MAX / kMaxShards);

struct GenerateSpec {
    std::uint64_t count = 0;
    std::uint64_t seed = 1;
    Shard shard;  // --shard K/N
    SamplingOptions sampling;
    GenerateOptions generate;

    // Shard K of N: the contiguous indices [count*K/N, count*(K+1)/N).
    std::uint64_t shard_first() const { return shard.first(count); }
    std::uint64_t shard_end() const { return shard.end(count); }
    // Everything that decides the rows, not the shard, threads or batch size.
    std::string config_json() const;
    std::string sweep_name() const;  // "generate-" + 12 hex digits of the config's SHA-256
};

// Throws CommandFailed (cli/command_failed.hpp) with a one-line message naming the bad option.
GenerateSpec make_generate_spec(std::uint64_t count, std::uint64_t seed, const std::string& shard,
                                const std::string& heights, const std::string& velocity,
                                const std::string& goal_height_h, double rotation_tolerance_deg,
                                const SamplingOptions& sampling, const GenerateOptions& generate);

}  // namespace reachdb::cli
