// reachdb synth: one reach motion from a trained network chain, written as a
// BVH, FBX or glb clip (format from the extension, written atomically), and
// optionally stored in a library (source network, the model registered).
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli/clip_writer.hpp"
#include "cli/commands.hpp"
#include "cli/model_option.hpp"
#include "cli/new_library_guard.hpp"
#include "cli/sweep_spec.hpp"
#include "core/nn/ik_correction.hpp"
#include "core/nn/measured_synthesis.hpp"
#include "core/text.hpp"
#include "db/library.hpp"
#include "db/model_registry.hpp"
#include "db/motion_store.hpp"
#include "exporters/model_file.hpp"
#include "exporters/motion_poses.hpp"

namespace reachdb::cli {

namespace {

namespace fs = std::filesystem;

struct SynthCli {
    std::string model;
    double height_m = 1.75;
    double velocity_mps = 1.2;
    std::string goal, goal_rot, out, library;
    double fps = 30;
    bool no_ik = false;
};

ExportFormat clip_format(const std::string& out) {
    std::string ext = fs::path(out).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".bvh") return ExportFormat::kBvh;
    if (ext == ".fbx") return ExportFormat::kFbx;
    if (ext == ".glb") return ExportFormat::kGlb;
    fail(Error{cat("-o '", out, "' has extension '", ext, "': valid are .bvh, .fbx, .glb")});
}

// In the units of `reachdb export` without a preset: BVH and FBX in centimetres, glb in metres.
Status write_motion_clip(const fs::path& path, ExportFormat format, const Motion& motion) {
    REACHDB_ASSIGN_OR_RETURN(auto poses, motion_poses(motion));
    REACHDB_ASSIGN_OR_RETURN(auto skeleton, make_skeleton(motion.params.height_m));
    return write_clip(path, format, default_preset(), BvhRootOffset::kZero, skeleton, poses,
                      motion.fps);
}

std::string mm(double m) { return cat(std::round(m * 1e5) / 100, " mm"); }
std::string deg(double rad) { return cat(std::round(rad_to_deg(rad) * 1000) / 1000, " deg"); }

void run_synth(const SynthCli& cli) {
    const ExportFormat format = clip_format(cli.out);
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
    ReachParams request = spec.request(0, workspaces);
    request.goal_ws = goal;  // exactly as typed, not through its decimal text
    if (spec.rotation == SweepSpec::Rotation::kNatural)
        request.goal_rot = workspaces.at(request.height_m).natural_rotation(goal);
    if (!workspaces.at(request.height_m).contains(goal))
        std::cerr << "reachdb: warning: goal " << cli.goal
                  << " is outside the workspace the training data "
                  << "covers for a " << cli.height_m << " m body (a sweep would skip it)\n";

    // The library before any work: a refused library writes no clip.
    std::optional<NewLibraryGuard> guard;
    std::optional<db::Library> lib;
    if (!cli.library.empty()) {
        guard.emplace(cli.library);
        lib = unwrap(db::Library::open(cli.library, {.access = db::Access::kCreate}));
    }
    auto chain = unwrap(load_model(cli.model));
    nn::SynthesisParams sp;
    sp.fps = spec.fps;
    sp.post_process = spec.ik;
    sp.corrector = nn::make_ik_corrector();
    auto out = unwrap(nn::synthesize_measured(chain, std::span(&request, 1), sp));
    const nn::MeasuredMotion& m = out.front();
    if (!m.motion) fail(Error{cat("synthesis failed: ", m.failure)});

    // The motion is stored in a transaction that commits once the clip is
    // written: both are there or neither.
    std::optional<db::WriteTransaction> txn;
    std::optional<int64_t> stored;
    if (lib) {
        txn.emplace(unwrap(db::WriteTransaction::begin(*lib)));
        db::MotionRecord record;
        record.motion = *m.motion;
        record.model_id = unwrap(db::register_model(*lib, cli.model, chain));
        stored = unwrap(db::insert_motions_in_transaction(*lib, std::span(&record, 1))).front();
    }
    check(write_motion_clip(cli.out, format, *m.motion));
    if (txn) {
        if (Status committed = txn->commit(); !committed) {
            std::error_code ec;
            fs::remove(cli.out, ec);
            fail(std::move(committed).error());
        }
        guard->keep();
    }
    const Motion& motion = *m.motion;
    std::cout << cli.out << ": " << motion.frames.size() << " frames at " << motion.fps << " fps, "
              << motion.duration_s << " s\n"
              << "hand to goal: " << mm(m.before.hand_position_m) << ", rotation "
              << deg(m.before.hand_rotation_rad) << ", foot slide " << mm(m.before.foot_slide_m)
              << " before IK\n";
    if (m.post_processed)
        std::cout << "hand to goal: " << mm(m.after.hand_position_m) << ", rotation "
                  << deg(m.after.hand_rotation_rad) << ", foot slide " << mm(m.after.foot_slide_m)
                  << " after IK\n";
    else
        std::cout << "no IK post-processing (--no-ik)\n";
    if (stored) std::cout << "stored as motion " << *stored << " in " << cli.library << "\n";
}

}  // namespace

void add_synth_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "synth", "Synthesize one reach motion as a clip with a trained network chain");
    auto o = std::make_shared<SynthCli>();
    cmd->add_option("model", o->model, "Model file (reachdb train; default: the shipped model)");
    cmd->add_option("--height", o->height_m, "Body height, metres (1.40 to 2.10)")
        ->capture_default_str();
    cmd->add_option("--velocity", o->velocity_mps, "Peak hand speed, m/s")->capture_default_str();
    cmd->add_option("--goal", o->goal,
                    "Goal palm position X,Y,Z in metres (character at the origin facing +Z, "
                    "left +X, Y up)")
        ->required();
    cmd->add_option(
        "--goal-rot", o->goal_rot,
        "Goal hand rotation W,X,Y,Z (default: natural, fingers from the shoulder toward the goal, "
        "thumb up, wrist mid-range)");
    cmd->add_option("--fps", o->fps, "Dense frame rate, frames/s")->capture_default_str();
    cmd->add_flag("--no-ik", o->no_ik, "No IK post-processing (the network's motion as it is)");
    cmd->add_option("-o,--out", o->out, "Clip file: .bvh, .fbx or .glb")->required();
    cmd->add_option("--library", o->library,
                    "Also store the motion in this library (created when missing)");
    cmd->callback([o] {
        o->model = model_or_default(o->model);
        run_synth(*o);
    });
}

}  // namespace reachdb::cli
