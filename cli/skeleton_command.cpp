// reachdb skeleton: the humanoid of a body height as BVH, in the rest T-pose
// or with a short demo motion (docs/bvh.md).
#include <iostream>
#include <map>
#include <memory>

#include "cli/commands.hpp"
#include "cli/result_output.hpp"
#include "core/demo_motion.hpp"
#include "core/motion.hpp"
#include "core/postures.hpp"
#include "core/skeleton.hpp"
#include "core/text.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/bvh.hpp"

namespace reachdb::cli {

namespace {
constexpr double kMinFps = 1.0;

struct SkeletonOptions {
    double height_m = 1.75;
    std::string output;
    std::string units = "cm";
    std::string root_offset = "zero";
    double fps = 30.0;
    bool demo_motion = false;
    bool json = false;
};

void run_skeleton(const SkeletonOptions& o) {
    auto skeleton = unwrap(make_skeleton(o.height_m));
    if (!(o.fps >= kMinFps && o.fps <= kMaxFps))
        fail(Error{cat("--fps ", o.fps, " is out of range: valid is ", kMinFps, " to ", kMaxFps)});
    const BvhUnits units = o.units == "m" ? BvhUnits::kMetres : BvhUnits::kCentimetres;
    auto parsed = parse_root_offset(o.root_offset);
    if (!parsed)
        fail(Error{cat("--bvh-root-offset: ", parsed.error().message), parsed.error().kind});
    const auto root_offset = *parsed;
    const std::vector<Pose> poses =
        o.demo_motion ? demo_motion(skeleton, o.fps) : std::vector<Pose>{rest_pose(skeleton)};
    const BvhClip clip = humanoid_clip(skeleton, poses, o.fps, units, root_offset);
    check(write_file_atomic(o.output, format_bvh(clip)));
    ResultOutput out(o.json);
    out.line(cat("reachdb: wrote ", o.output, " (", clip.frames.size(), " frame",
                 clip.frames.size() == 1 ? "" : "s", ", ", o.units, ")"));
    out.fields() = {{"bvh", o.output},
                    {"height_m", o.height_m},
                    {"frames", clip.frames.size()},
                    {"units", o.units}};
    out.finish();
}
}  // namespace

void add_skeleton_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("skeleton", "Write the humanoid of a body height as BVH");
    auto o = std::make_shared<SkeletonOptions>();
    cmd->add_option("--height", o->height_m,
                    cat("Body height in metres (", kMinHeightM, " to ", kMaxHeightM, ")"))
        ->capture_default_str();
    cmd->add_option("-o,--output", o->output, "BVH file to write")->required();
    add_json_flag(cmd, o->json);
    cmd->add_option("--units", o->units, "Length unit of the file")
        ->check(CLI::IsMember({"cm", "m"}))
        ->capture_default_str();
    cmd->add_option("--fps", o->fps, cat("Frames per second (", kMinFps, " to ", kMaxFps, ")"))
        ->capture_default_str();
    cmd->add_option("--bvh-root-offset", o->root_offset,
                    "Root OFFSET: zero (every reader agrees) or rest (the rest Hips)")
        ->capture_default_str();
    cmd->add_flag(
        "--demo-motion", o->demo_motion,
        "Write a 1.5 s test motion (a right-arm forward reach) instead of the rest T-pose");
    cmd->callback([o] { run_skeleton(*o); });
}

}  // namespace reachdb::cli
