// reachdb dataset: the chain's training data as `reachdb train` would see it
// (the same library motions, filters, split and recipe) written as NumPy
// arrays plus dataset.json into a folder, for trainers outside reachdb
// (python/reachdb_torch: PyTorch DDP; docs/pytorch.md). All files appear
// together or not at all (exporters/dataset_folder.hpp).
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/recipe_options.hpp"
#include "cli/result_output.hpp"
#include "cli/training_source.hpp"
#include "core/text.hpp"
#include "db/sha256.hpp"
#include "exporters/dataset_folder.hpp"

namespace reachdb::cli {

namespace {

struct DatasetCli {
    std::string library;
    std::string output;
    RecipeOptions recipe;
    TrainingFilter filter;
    bool force = false;
    bool json = false;
};

std::string sha256_of(const nn::MatrixRM& m) {
    return db::sha256_hex(std::span<const unsigned char>(
        reinterpret_cast<const unsigned char*>(m.data()), std::size_t(m.size()) * sizeof(float)));
}

std::string joined(const std::vector<std::string>& words) {
    std::string out;
    for (const std::string& w : words) out += (out.empty() ? "" : " ") + w;
    return out;
}

void run_dataset(const DatasetCli& cli) {
    nn::TrainParams recipe;
    apply_recipe_options(cli.recipe, recipe);
    // Before the library is read: the folder's own check comes after the writing.
    const std::filesystem::path header = std::filesystem::path(cli.output) / kDatasetHeaderName;
    std::error_code ec;
    if (!cli.force && std::filesystem::exists(header, ec))
        fail(Error{cat("'", header.string(),
                       "' exists: write into another folder or pass --force to replace it")});
    const TrainingSet set = load_training_set(cli.library, cli.filter);
    std::vector<std::string> train_options = recipe_arguments(recipe);
    for (const std::string& a : training_filter_arguments(cli.filter)) train_options.push_back(a);

    DatasetFolder folder;
    folder.dataset = &set.dataset;
    folder.split = set.split;
    folder.motion_ids = set.data.ids;
    folder.recipe = recipe;
    folder.label = training_label(cli.library, cli.filter);
    folder.source = {
        {"library", cli.library},
        {"train_options", train_options},
        // Of the arrays' bytes (numpy: hashlib.sha256(a.tobytes())): the data
        // itself, where the library file's bytes change with every write.
        {"data_sha256",
         {{"keyframes", sha256_of(set.dataset.keyframes)},
          {"conditions", sha256_of(set.dataset.conditions)}}},
    };
    check(write_dataset_folder(cli.output, folder, cli.force));
    ResultOutput result(cli.json);
    result.line(cat("wrote ", set.dataset.size(), " motions (", set.split.training.size(),
                    " training, ", set.split.validation.size(), " held out by the library) to ",
                    cli.output, "/", kDatasetHeaderName,
                    "; the matching train options: ", printable(joined(train_options))));
    result.fields() = {{"folder", cli.output},
                       {"motions", set.dataset.size()},
                       {"training", set.split.training.size()},
                       {"validation", set.split.validation.size()},
                       {"train_options", train_options}};
    result.finish();
}

}  // namespace

void add_dataset_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "dataset",
        "Write the chain's training data as NumPy arrays and dataset.json into a folder\nThe "
        "motions, split and normalisers `reachdb train` with the same options uses, for "
        "trainers outside reachdb (python/reachdb_torch)");
    auto o = std::make_shared<DatasetCli>();
    cmd->add_option("library", o->library, "Library file with ground-truth motions")->required();
    cmd->add_option("-o,--output", o->output, "Folder to write (created when missing)")->required();
    add_recipe_options(cmd, o->recipe);
    cmd->add_flag("--force", o->force, "Replace a dataset already in the folder");
    add_json_flag(cmd, o->json);
    add_training_filter_options(cmd, o->filter);
    cmd->callback([o] { run_dataset(*o); });
}

}  // namespace reachdb::cli
