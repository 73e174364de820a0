#pragma once
// Many reach motions on N threads. Motion i is sampled and generated from
// (seed, i) alone, and lands in slot i, so the output is the same whatever
// the thread count or scheduling. A left-hand motion is generated as the
// right-hand reach toward the mirrored goal and then mirrored (core/mirror.hpp);
// its metrics, measured before mirroring, hold for the mirror image.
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
    Hand hand = Hand::kRight;  // sample_hand(seed, index, sampling.hands)
    ReachParams params;        // the goal of `hand` (the mirrored sample for the left)
    bool validation = false;   // held-out split, is_validation(seed, index)
    ReachOutcome outcome;
};

Result<std::vector<BatchItem>> generate_batch(const BatchOptions& options);

}  // namespace reachdb
