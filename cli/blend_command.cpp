// reachdb blend: one reach motion blended from a library's ground-truth
// example motions by a classic method (k nearest neighbours, radial basis
// functions, barycentric over a Delaunay tetrahedralisation: core/blend),
// made a motion by the network's own synthesis (spline, end anchoring, the
// same IK post-processing) and written as a clip like `reachdb synth`.
#include <iostream>

#include "cli/blend_examples.hpp"
#include "cli/clip_request.hpp"
#include "cli/commands.hpp"
#include "core/blend/blend_method.hpp"
#include "core/text.hpp"
#include "db/library.hpp"
#include "db/training_data.hpp"

namespace reachdb::cli {

namespace {

struct BlendCli {
    std::string library;
    std::string method = "knn";
    ClipRequestCli clip;
};

void run_blend(const BlendCli& cli) {
    const blend::MethodKind kind = unwrap(blend::parse_method(cli.method));
    const ClipRequest request = clip_request(cli.clip);
    auto lib = unwrap(db::Library::open(cli.library, {.access = db::Access::kReadOnly}));
    const db::TrainingData data =
        load_blend_examples(lib, cli.library, "generate some (reachdb generate)");
    const auto set = unwrap(blend::ExampleSet::make(data.motions));
    const auto method = unwrap(blend::make_method(kind, set));
    const blend::BlendWeights weights = method->weights(request.params);
    if (weights.fallback) std::cerr << "reachdb: " << cli.method << ": " << weights.note << "\n";
    auto out = unwrap(nn::synthesize_measured(blend::blend_maker(*method, set),
                                              std::span(&request.params, 1), request.synthesis));
    const nn::MeasuredMotion& m = out.front();
    if (!m.motion) fail(Error{cat("blending failed: ", m.failure)});
    ResultOutput result(cli.clip.json);
    write_and_report(cli.clip, request, m, result);
    result.line(cat("blended ", weights.examples.size(), " of ", set.size(), " example motions by ",
                    cli.method));
    result.fields()["method"] = cli.method;
    result.fields()["examples_blended"] = weights.examples.size();
    result.fields()["examples"] = set.size();
    result.finish();
}

}  // namespace

void add_blend_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "blend",
        "Blend one reach motion from a library's ground-truth examples (knn, rbf, barycentric) "
        "and write it as a clip");
    auto o = std::make_shared<BlendCli>();
    cmd->add_option("library", o->library, "Library whose ground-truth motions are the examples")
        ->required();
    cmd->add_option("--method", o->method, "Blending method: knn, rbf or barycentric")
        ->capture_default_str();
    add_clip_request_options(cmd, o->clip, "the blended motion");
    cmd->callback([o] { run_blend(*o); });
}

}  // namespace reachdb::cli
