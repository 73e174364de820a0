#pragma once
// The options that pick what each network of the chain learns from and
// predicts: its input pose (chained or ground truth), its outputs (pose or
// change) and its goal input (world or from the palm). `reachdb train`
// trains by them; `reachdb dataset` writes the data they select.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "core/nn/trainer.hpp"

namespace reachdb::cli {

struct RecipeOptions {
    std::string inputs = "chained";
    std::string outputs = "pose";
    std::string goal_input = "world";
};

// --inputs, --outputs, --goal-input on a subcommand.
void add_recipe_options(CLI::App* command, RecipeOptions& options);

// Sets params' inputs, outputs and goal input; a bad value fails with one line.
void apply_recipe_options(const RecipeOptions& options, nn::TrainParams& params);

// The same recipe as `reachdb train` arguments: {"--inputs", "chained", ...}.
std::vector<std::string> recipe_arguments(const nn::TrainParams& params);

}  // namespace reachdb::cli
