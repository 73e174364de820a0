#pragma once
// Many reach motions on N threads. Motion i is sampled and generated from
// (seed, i) alone, and lands in slot i, so the output is the same whatever
// the thread count or scheduling.
#include <cstdint>
#include <vector>

#include "core/generate/reach_generator.hpp"
#include "core/generate/reach_sampler.hpp"

namespace reachdb {

struct BatchOptions {
    std::uint64_t seed = 1;
    std::uint64_t first_index = 0;
    std::uint64_t count = 1000;
    int threads = 0;  // 0: all hardware threads
    SamplingOptions sampling;
    GenerateOptions generate;

    Status validate() const;
};

struct BatchItem {
    std::uint64_t index = 0;
    ReachParams params;
    bool validation = false;  // held-out split, is_validation(seed, index)
    ReachOutcome outcome;
};

Result<std::vector<BatchItem>> generate_batch(const BatchOptions& options);

}  // namespace reachdb
