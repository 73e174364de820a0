#pragma once
// The example motions of the blending commands (blend, sweep --method knn|rbf|barycentric).
#include <string>
#include <string_view>

#include "db/library.hpp"
#include "db/training_data.hpp"

namespace reachdb::cli {

// The right-hand ground-truth motions of `lib` (whose path is `name`); none
// is a one-line error naming the library and `what_to_do`.
db::TrainingData load_blend_examples(db::Library& lib, const std::string& name,
                                     std::string_view what_to_do);

}  // namespace reachdb::cli
