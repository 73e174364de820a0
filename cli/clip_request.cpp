#include "cli/clip_request.hpp"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli/clip_writer.hpp"
#include "cli/command_failed.hpp"
#include "cli/sweep_spec.hpp"
#include "core/nn/ik_correction.hpp"
#include "core/text.hpp"
#include "exporters/motion_poses.hpp"

namespace reachdb::cli {

namespace {

namespace fs = std::filesystem;

ExportFormat clip_format(const std::string& out) {
    std::string ext = fs::path(out).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".bvh") return ExportFormat::kBvh;
    if (ext == ".fbx") return ExportFormat::kFbx;
    if (ext == ".glb") return ExportFormat::kGlb;
    fail(Error{cat("-o '", out, "' has extension '", ext, "': valid are .bvh, .fbx, .glb")});
}

std::string mm(double m) { return cat(std::round(m * 1e5) / 100, " mm"); }
std::string deg(double rad) { return cat(std::round(rad_to_deg(rad) * 1000) / 1000, " deg"); }

}  // namespace

void add_clip_request_options(CLI::App* cmd, ClipRequestCli& o, const std::string& what) {
    cmd->add_option("--height", o.height_m, "Body height, metres (1.40 to 2.10)")
        ->capture_default_str();
    cmd->add_option("--velocity", o.velocity_mps, "Peak hand speed, m/s")->capture_default_str();
    cmd->add_option("--goal", o.goal,
                    "Goal palm position X,Y,Z in metres (character at the origin facing +Z, "
                    "left +X, Y up)")
        ->required();
    cmd->add_option(
        "--goal-rot", o.goal_rot,
        "Goal hand rotation W,X,Y,Z (default: natural, fingers from the shoulder toward the goal, "
        "thumb up, wrist mid-range)");
    cmd->add_option("--fps", o.fps, "Dense frame rate, frames/s")->capture_default_str();
    cmd->add_flag("--no-ik", o.no_ik, cat("No IK post-processing (", what, " as it is)"));
    add_json_flag(cmd, o.json);
    cmd->add_option("-o,--out", o.out, "Clip file: .bvh, .fbx or .glb")->required();
}

ClipRequest clip_request(const ClipRequestCli& cli) {
    ClipRequest r;
    r.format = clip_format(cli.out);
    SweepOptions so;
    so.heights = cat(cli.height_m);
    so.velocities = cat(cli.velocity_mps);
    const Vec3 goal = parse_point("--goal", cli.goal);
    so.goal_x = cat(goal.x()), so.goal_y = cat(goal.y()), so.goal_z = cat(goal.z());
    if (!cli.goal_rot.empty()) so.goal_rot = cli.goal_rot;
    so.fps = cli.fps;
    so.ik = !cli.no_ik;
    so.names = {"--height", "--velocity", "--goal X", "--goal Y", "--goal Z", "--goal-rot"};
    // The same checks and rules as one item of a sweep.
    if (!std::isfinite(cli.height_m))
        fail(Error{cat("--height ", cli.height_m, " is not a finite number")});
    if (!std::isfinite(cli.velocity_mps))
        fail(Error{cat("--velocity ", cli.velocity_mps, " is not a finite number")});
    const SweepSpec spec = make_sweep_spec(so);
    WorkspaceCache workspaces;
    r.params = spec.request(0, workspaces);
    r.params.goal_ws = goal;  // exactly as typed, not through its decimal text
    if (spec.rotation == SweepSpec::Rotation::kNatural)
        r.params.goal_rot = workspaces.at(r.params.height_m).natural_rotation(goal);
    if (!workspaces.at(r.params.height_m).contains(goal))
        std::cerr << "reachdb: warning: goal " << cli.goal
                  << " is outside the workspace the training data "
                  << "covers for a " << cli.height_m << " m body (a sweep would skip it)\n";
    r.synthesis.fps = spec.fps;
    r.synthesis.post_process = spec.ik;
    r.synthesis.corrector = nn::make_ik_corrector();
    return r;
}

// In the units of `reachdb export` without a preset: BVH and FBX in centimetres, glb in metres.
void write_clip_of(const ClipRequestCli& cli, const ClipRequest& request, const Motion& motion) {
    auto poses = unwrap(motion_poses(motion));
    auto skeleton = unwrap(make_skeleton(motion.params.height_m));
    check(write_clip(cli.out, request.format, default_preset(), BvhRootOffset::kZero, skeleton,
                     poses, motion.fps));
}

nlohmann::ordered_json residuals_json(const nn::SynthesisResiduals& r) {
    return {{"hand_position_m", r.hand_position_m},
            {"hand_rotation_rad", r.hand_rotation_rad},
            {"foot_slide_m", r.foot_slide_m}};
}

void report_clip(const ClipRequestCli& cli, const nn::MeasuredMotion& m, ResultOutput& out) {
    const Motion& motion = *m.motion;
    out.line(cat(cli.out, ": ", motion.frames.size(), " frames at ", motion.fps, " fps, ",
                 motion.duration_s, " s"));
    out.line(cat("hand to goal: ", mm(m.before.hand_position_m), ", rotation ",
                 deg(m.before.hand_rotation_rad), ", foot slide ", mm(m.before.foot_slide_m),
                 " before IK"));
    if (m.post_processed)
        out.line(cat("hand to goal: ", mm(m.after.hand_position_m), ", rotation ",
                     deg(m.after.hand_rotation_rad), ", foot slide ", mm(m.after.foot_slide_m),
                     " after IK"));
    else
        out.line("no IK post-processing (--no-ik)");
    auto& j = out.fields();
    j["clip"] = cli.out;
    j["frames"] = motion.frames.size();
    j["fps"] = motion.fps;
    j["duration_s"] = motion.duration_s;
    j["before_ik"] = residuals_json(m.before);
    j["after_ik"] = m.post_processed ? residuals_json(m.after) : nlohmann::ordered_json(nullptr);
}

void write_and_report(const ClipRequestCli& cli, const ClipRequest& request,
                      const nn::MeasuredMotion& m, ResultOutput& out) {
    write_clip_of(cli, request, *m.motion);
    report_clip(cli, m, out);
}

}  // namespace reachdb::cli
