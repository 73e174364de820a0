#pragma once
// Every subcommand registers itself on the app; main.cpp only lists them.
#include <CLI/CLI.hpp>

#include "cli/command_failed.hpp"

namespace reachdb::cli {

// A command that ran to its end with an outcome for scripts (check: problems
// found): main exits with `code` after everything printed.
struct CommandExit {
    int code;
};

void add_generate_command(CLI::App& app);
void add_train_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_dataset_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_blend_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_query_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_export_model_command(CLI::App& app);
void add_preview_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_import_command(CLI::App& app);
void add_merge_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_skeleton_command(CLI::App& app);

}  // namespace reachdb::cli
