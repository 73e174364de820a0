#pragma once
// Where `reachdb train` takes its data from and what a model remembers of
// it: the library's ground-truth motions, optionally filtered by height,
// velocity, tags and a limit (the filters of `reachdb query`), with the
// library's own validation split. The model's dataset label holds these as
// JSON, so `reachdb eval` rebuilds exactly the dataset the model was trained
// on and finds its held-out motions.
#include <CLI/CLI.hpp>
#include <string>

#include "cli/motion_filter_options.hpp"
#include "core/nn/chain_dataset.hpp"
#include "db/training_data.hpp"

namespace reachdb::cli {

struct TrainingFilter {
    std::string height, velocity;  // "MIN:MAX", either end may be empty
    std::vector<std::string> tags;
    std::string limit;  // the first N motions by id

    bool empty() const {
        return height.empty() && velocity.empty() && tags.empty() && limit.empty();
    }
};

// --height, --velocity, --tag, --limit on a subcommand.
void add_training_filter_options(CLI::App* command, TrainingFilter& filter);

// The filter as the options that give it: {"--height", "1.6:1.8", "--tag", "a", ...}.
std::vector<std::string> training_filter_arguments(const TrainingFilter& filter);

// {"library": "x.db", "source": "ground-truth", "split": "library", "height": "1.6:1.8", ...}
std::string training_label(const std::string& library_path, const TrainingFilter& filter);
// The filter of a label written by training_label; an empty filter for a
// label that is not one (a model trained by other means).
TrainingFilter filter_from_label(const std::string& label);

struct TrainingSet {
    db::TrainingData data;
    nn::ChainDataset dataset;
    nn::DataSplit split;  // the library's
    double load_s = 0;    // reading the library
};

// Loads and checks the data: one-line errors (CommandFailed) for a missing
// library, no motions, a split without training or validation motions.
TrainingSet load_training_set(const std::string& library_path, const TrainingFilter& filter);

}  // namespace reachdb::cli
