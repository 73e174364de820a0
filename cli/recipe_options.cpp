#include "cli/recipe_options.hpp"

#include <initializer_list>
#include <utility>

#include "cli/command_failed.hpp"
#include "core/text.hpp"

namespace reachdb::cli {

void add_recipe_options(CLI::App* cmd, RecipeOptions& o) {
    cmd->add_option("--inputs", o.inputs,
                    "Input pose of networks 2-10: chained (the previous networks' prediction, as "
                    "in synthesis) or ground-truth (the paper's teacher forcing)")
        ->capture_default_str();
    cmd->add_option("--outputs", o.outputs,
                    "What each network predicts: pose (the next keyframe, the paper's) or change "
                    "(its change from the input keyframe)")
        ->capture_default_str();
    cmd->add_option("--goal-input", o.goal_input,
                    "The goal position each network sees: world (the paper's) or palm (from the "
                    "input pose's palm)")
        ->capture_default_str();
}

namespace {
// The value of a named choice; any other text fails with one line.
template <class E>
E choice(const char* option, const std::string& text,
         std::initializer_list<std::pair<const char*, E>> choices, const char* valid) {
    for (const auto& [name, value] : choices)
        if (text == name) return value;
    fail(Error{cat(option, " '", text, "' is invalid: valid is ", valid)});
}
}  // namespace

void apply_recipe_options(const RecipeOptions& o, nn::TrainParams& p) {
    using nn::GoalInput, nn::TrainingInputs, nn::TrainingOutputs;
    p.inputs = choice<TrainingInputs>(
        "--inputs", o.inputs,
        {{"chained", TrainingInputs::kChained}, {"ground-truth", TrainingInputs::kGroundTruth}},
        "ground-truth or chained");
    p.outputs = choice<TrainingOutputs>(
        "--outputs", o.outputs,
        {{"pose", TrainingOutputs::kPose}, {"change", TrainingOutputs::kChange}}, "pose or change");
    p.goal_input = choice<GoalInput>("--goal-input", o.goal_input,
                                     {{"world", GoalInput::kWorld}, {"palm", GoalInput::kFromPalm}},
                                     "world or palm");
}

std::vector<std::string> recipe_arguments(const nn::TrainParams& p) {
    return {"--inputs",     nn::training_inputs_name(p.inputs),
            "--outputs",    nn::training_outputs_name(p.outputs),
            "--goal-input", nn::goal_input_name(p.goal_input)};
}

}  // namespace reachdb::cli
