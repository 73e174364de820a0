// reachdb export-model: the network chain as one ONNX graph for the runtimes
// of game engines (exporters/onnx_chain.hpp, docs/onnx.md), written atomically.
#include <filesystem>
#include <memory>

#include "cli/commands.hpp"
#include "cli/model_option.hpp"
#include "cli/result_output.hpp"
#include "core/text.hpp"
#include "exporters/model_file.hpp"
#include "exporters/onnx_chain.hpp"

namespace reachdb::cli {

namespace {

struct ExportModelCli {
    std::string model;
    std::string out;
    bool json = false;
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
    const std::string outputs(nn::training_outputs_name(chain.params.outputs));
    const std::string goal_input(nn::goal_input_name(chain.params.goal_input));
    const std::string weights(nn::weight_precision_name(chain.weights));
    ResultOutput result(cli.json);
    result.line(cat(printable(cli.out), ": the chain of ", printable(cli.model), " as ONNX (opset ",
                    kOnnxOpset, ", ", ec ? 0 : bytes, " bytes; outputs ", outputs, ", goal input ",
                    goal_input, ", stored weights ", weights, ")"));
    result.fields() = {{"onnx", printable(cli.out)}, {"model", printable(cli.model)},
                       {"opset", kOnnxOpset},        {"bytes", ec ? 0 : bytes},
                       {"outputs", outputs},         {"goal_input", goal_input},
                       {"weights", weights}};
    result.finish();
}

}  // namespace

void add_export_model_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "export-model",
        "Write a network chain as one ONNX graph for engine runtimes (docs/onnx.md)");
    auto o = std::make_shared<ExportModelCli>();
    cmd->add_option("model", o->model, "Model file (reachdb train; default: the shipped model)");
    cmd->add_option("-o,--out", o->out, "ONNX file (.onnx)")->required();
    add_json_flag(cmd, o->json);
    cmd->callback([o] {
        o->model = model_or_default(o->model);
        run_export_model(*o);
    });
}

}  // namespace reachdb::cli
