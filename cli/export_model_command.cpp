// reachdb export-model: the network chain as one ONNX graph for the runtimes
// of game engines (exporters/onnx_chain.hpp, docs/onnx.md), written atomically.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/model_option.hpp"
#include "core/text.hpp"
#include "exporters/model_file.hpp"
#include "exporters/onnx_chain.hpp"

namespace reachdb::cli {

namespace {

struct ExportModelCli {
    std::string model;
    std::string out;
};

void run_export_model(const ExportModelCli& cli) {
    const std::string extension = std::filesystem::path(cli.out).extension().string();
    if (extension != ".onnx")
        fail(Error{cat("-o '", printable(cli.out), "' has extension '", printable(extension),
                       "': valid is .onnx")});
    const nn::NetworkChain chain = unwrap(load_model(cli.model));
    check(write_onnx_chain(cli.out, chain));
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(cli.out, ec);
    std::cout << printable(cli.out) << ": the chain of " << printable(cli.model)
              << " as ONNX (opset " << kOnnxOpset << ", " << (ec ? 0 : bytes) << " bytes; outputs "
              << nn::training_outputs_name(chain.params.outputs) << ", goal input "
              << nn::goal_input_name(chain.params.goal_input) << ", stored weights "
              << nn::weight_precision_name(chain.weights) << ")\n";
}

}  // namespace

void add_export_model_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "export-model",
        "Write a network chain as one ONNX graph for engine runtimes (docs/onnx.md)");
    auto o = std::make_shared<ExportModelCli>();
    cmd->add_option("model", o->model, "Model file (reachdb train; default: the shipped model)");
    cmd->add_option("-o,--out", o->out, "ONNX file (.onnx)")->required();
    cmd->callback([o] {
        o->model = model_or_default(o->model);
        run_export_model(*o);
    });
}

}  // namespace reachdb::cli
