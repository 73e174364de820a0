#include "cli/blend_examples.hpp"

#include "cli/command_failed.hpp"
#include "core/text.hpp"

namespace reachdb::cli {

db::TrainingData load_blend_examples(db::Library& lib, const std::string& name,
                                     std::string_view what_to_do) {
    db::TrainingData data = unwrap(db::load_training_data(lib));
    if (data.motions.empty())
        fail(Error{cat(name, " holds no right-hand ground-truth motions to blend: ", what_to_do)});
    return data;
}

}  // namespace reachdb::cli
