#pragma once
// --shard K/N of `reachdb generate` and `reachdb sweep`: shard K of N does the
// contiguous items [n*K/N, (n*(K+1))/N) of the n a single run does, so the N
// shards cover every item once and `reachdb merge` puts them back together.
#include <cstdint>
#include <string>

namespace reachdb::cli {

// Beyond this many shards a slice is a handful of motions: a typo, not a cluster.
inline constexpr std::uint64_t kMaxShards = 1'000'000;

struct Shard {
    std::uint64_t index = 0;  // K
    std::uint64_t count = 1;  // N

    // The slice of items 0..n-1; n * kMaxShards must fit in 64 bits.
    std::uint64_t first(std::uint64_t n) const { return n * index / count; }
    std::uint64_t end(std::uint64_t n) const { return n * (index + 1) / count; }
    std::string text() const;  // "K/N"
};

// "K/N" with 0 <= K < N <= kMaxShards. Throws CommandFailed (cli/command_failed.hpp)
// with the one-line message naming the text.
Shard parse_shard(const std::string& text);

}  // namespace reachdb::cli
