// reachdb synth: one reach motion from a trained network chain, written as a
// BVH, FBX or glb clip (format from the extension, written atomically), and
// optionally stored in a library (source network, the model registered).
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli/character_clip.hpp"
#include "cli/clip_request.hpp"
#include "cli/commands.hpp"
#include "cli/model_option.hpp"
#include "cli/new_library_guard.hpp"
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
    ClipRequestCli clip;
    std::string library;
    CharacterCli character;
};

void run_synth(const SynthCli& cli) {
    // The character first: its height is the request's.
    const std::optional<LoadedCharacter> character = load_character(cli.character);
    ClipRequestCli clip = cli.clip;
    if (character) clip.height_m = character->proxy.skeleton.height_m;
    const ClipRequest request = clip_request(clip);

    // The library before any work: a refused library writes no clip.
    std::optional<NewLibraryGuard> guard;
    std::optional<db::Library> lib;
    if (!cli.library.empty()) {
        guard.emplace(cli.library);
        lib = unwrap(db::Library::open(cli.library, {.access = db::Access::kCreate}));
    }
    auto chain = unwrap(load_model(cli.model));
    auto out =
        unwrap(nn::synthesize_measured(chain, std::span(&request.params, 1), request.synthesis));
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
    ResultOutput result(cli.clip.json);
    if (character) {
        const Motion on = on_character(*character, *m.motion);
        check(write_character_clip(cli.clip.out, request.format, default_preset(), *character,
                                   unwrap(motion_poses(on)), on.fps));
        report_character(*character, on, result);
    } else {
        write_clip_of(cli.clip, request, *m.motion);
    }
    if (txn) {
        if (Status committed = txn->commit(); !committed) {
            std::error_code ec;
            fs::remove(cli.clip.out, ec);
            fail(std::move(committed).error());
        }
        guard->keep();
    }
    report_clip(cli.clip, m, result);
    if (stored) result.line(cat("stored as motion ", *stored, " in ", cli.library));
    result.fields()["stored_motion"] = stored ? nlohmann::ordered_json(*stored) : nullptr;
    result.finish();
}

}  // namespace

void add_synth_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "synth", "Synthesize one reach motion as a clip with a trained network chain");
    auto o = std::make_shared<SynthCli>();
    cmd->add_option("model", o->model, "Model file (reachdb train; default: the shipped model)");
    add_clip_request_options(cmd, o->clip, "the network's motion");
    cmd->add_option("--library", o->library,
                    "Also store the motion in this library (created when missing)");
    add_character_options(cmd, o->character)->excludes(cmd->get_option("--height"));
    cmd->callback([o] {
        o->model = model_or_default(o->model);
        run_synth(*o);
    });
}

}  // namespace reachdb::cli
