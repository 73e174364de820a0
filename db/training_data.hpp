#pragma once
// The training data of the network chain as a library holds it: the
// ground-truth motions with their 11 keyframes and parameters (never the
// dense frames), in id order, and the generator's validation flag of each
// (motions.is_validation, 10 % by default) so the held-out split of the
// library is the one training leaves out and evaluation reports on.
#include <cstdint>
#include <optional>
#include <vector>

#include "core/motion.hpp"
#include "core/nn/chain_dataset.hpp"
#include "db/library.hpp"
#include "db/query.hpp"

namespace reachdb::db {

struct TrainingData {
    std::vector<int64_t> ids;  // motion ids, ascending
    // Source, params, keyframes, duration, fps and the stored metrics; no dense frames.
    std::vector<Motion> motions;
    std::vector<int8_t> validation;  // per motion: 1 held out, 0 training, -1 not recorded
};

// Every ground-truth right-hand motion (libraries that record the hand), or those a query selects
// (its source must be ground-truth or unset; the rows keep id order whatever the query's order).
Result<TrainingData> load_training_data(Library& library, const std::optional<Query>& filter = {});

// The library's split as rows of the data; fails when a motion has no flag
// or a side is empty.
Result<nn::DataSplit> library_split(const TrainingData& data);

}  // namespace reachdb::db
