// reachdb export: motions of a library as BVH, FBX or glb clips with a
// manifest.json (and optionally a blend-space layout), selected by the
// query filters or by id (docs/export.md).
//
// Atomic: the clips and the manifest are written into a StagedFolder
// (exporters/staged_folder.hpp) and published into --out together, manifest
// last, so --out never holds a clip of a failed run, and a manifest only
// when every clip it lists is there.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "cli/blend_space.hpp"
#include "cli/blend_space_json.hpp"
#include "cli/character_clip.hpp"
#include "cli/clip_writer.hpp"
#include "cli/commands.hpp"
#include "cli/export_preset.hpp"
#include "cli/json_text.hpp"
#include "cli/motion_filter_options.hpp"
#include "cli/progress_line.hpp"
#include "cli/result_output.hpp"
#include "core/resample.hpp"
#include "core/text.hpp"
#include "db/catalog.hpp"
#include "db/imported_clip.hpp"
#include "db/library.hpp"
#include "db/motion_store.hpp"
#include "db/provenance.hpp"
#include "db/query.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/bvh.hpp"
#include "exporters/bvh_rig.hpp"
#include "exporters/clip_names.hpp"
#include "exporters/export_manifest.hpp"
#include "exporters/export_rig.hpp"
#include "exporters/godot_import.hpp"
#include "exporters/motion_poses.hpp"
#include "exporters/staged_folder.hpp"

namespace reachdb::cli {

namespace {

namespace fs = std::filesystem;

// BVH stores 1 / fps as Frame Time with 10 significant digits: a rate this
// close to a whole number is that number (30.000000003 is 30).
constexpr double kWholeFpsTolerance = 1e-6;

struct ExportOptions {
    std::string library;
    std::string format;
    std::string out;
    std::vector<std::string> ids;
    std::string preset, blend_space, fps;
    std::string bvh_root_offset = "zero";
    bool force = false;
    bool quiet = false;
    bool json = false;
    bool normalize_time = false;
    CharacterCli character;
};

struct ExportSettings {
    ExportFormat format = ExportFormat::kBvh;
    ExportPreset preset = default_preset();
    std::optional<double> fps;
    std::vector<BlendAxis> blend_axes;
    BvhRootOffset bvh_root_offset = BvhRootOffset::kZero;
    bool normalize_time = false;  // each blend space's clips resampled to its mean duration
    std::optional<LoadedCharacter> character;  // --character: clips on the user's skeleton
};

ExportSettings to_settings(const ExportOptions& o) {
    ExportSettings s;
    s.format = unwrap(parse_format(o.format));
    auto root_offset = parse_root_offset(o.bvh_root_offset);
    if (!root_offset)
        fail(Error{cat("--bvh-root-offset: ", root_offset.error().message),
                   root_offset.error().kind});
    s.bvh_root_offset = *root_offset;
    if (!o.preset.empty()) s.preset = unwrap(find_preset(o.preset));
    s.fps = s.preset.fps;
    if (!o.fps.empty()) {
        char* end = nullptr;
        const double fps = std::strtod(o.fps.c_str(), &end);
        if (end != o.fps.c_str() + o.fps.size() || !valid_fps(fps))
            fail(Error{cat("--fps '", o.fps, "' is not a frame rate: valid are numbers in (0, ",
                           kMaxFps, "]")});
        s.fps = fps;
    }
    if (!o.blend_space.empty()) s.blend_axes = unwrap(parse_blend_axes(o.blend_space));
    if (o.normalize_time && s.blend_axes.empty())
        fail(
            Error{"--normalize-time needs --blend-space: it resamples the clips of each blend "
                  "space to one duration"});
    s.normalize_time = o.normalize_time;
    s.character = load_character(o.character);
    return s;
}

std::string file_name(const std::string& stem, ExportFormat f) {
    return cat(stem, ".", format_name(f));
}

// The skeleton of a clip of `joints` joints as written in the settings' format
// (a preset's root joint is added in FBX and glb).
ManifestSkeleton written_skeleton(std::size_t joints, bool humanoid, const ExportSettings& s) {
    const bool root = s.preset.root_joint && s.format != ExportFormat::kBvh;
    return {static_cast<int>(joints) + (root ? 1 : 0),
            humanoid ? kHumanoidJointNames : kFileJointNames};
}

// A clip written into the staging folder, or skipped with the reason.
struct WrittenClip {
    ManifestClip clip;
    std::optional<std::string> skip_reason;
    std::optional<MotionMetrics> metrics;  // measured on the character, over the library's
};

Result<WrittenClip> write_imported(db::Library& lib, const db::MotionSummary& m,
                                   const ExportSettings& s, const fs::path& dir) {
    WrittenClip w;
    if (s.character) {
        w.skip_reason =
            "imported clips have no reach goal to re-solve: --character retargets "
            "reachdb's motions only";
        return w;
    }
    REACHDB_ASSIGN_OR_RETURN(auto file, db::read_imported_file(lib, m.id));
    w.clip.file = file_name(imported_clip_stem(m.id, file.file_name), s.format);
    auto clip = parse_bvh(file.bytes, 0.01);
    if (!clip)
        return Error{
            cat("motion ", m.id, ": stored file ", file.file_name, ": ", clip.error().message),
            clip.error().kind};
    // The import unit is not stored: the stored offsets (metres) tell it.
    REACHDB_ASSIGN_OR_RETURN(auto skel, db::read_skeleton(lib, m.skeleton_id));
    clip->metres_per_unit = metres_per_unit_from_offsets(*clip, skel.offsets_m);
    w.clip.units = clip->metres_per_unit == 1.0 ? "m" : "cm";
    double fps = 1.0 / clip->frame_time_s;
    if (std::abs(fps - std::round(fps)) < kWholeFpsTolerance) fps = std::round(fps);
    w.clip.fps = fps;
    w.clip.frame_count = static_cast<int64_t>(clip->frames.size());
    auto poses = humanoid_poses(*clip);
    w.clip.skeleton = written_skeleton(clip->joints.size(), poses.ok(), s);
    if (s.format == ExportFormat::kBvh) {
        // Written back as imported, byte for byte: no unit, axis or rate change.
        w.clip.axes_unknown = true;
        REACHDB_TRY(write_file_atomic(dir / w.clip.file, file.bytes));
        return w;
    }
    w.clip.fps = s.fps.value_or(fps);
    w.clip.units = clip_units(s.format, s.preset);
    if (poses) {
        const std::vector<Pose> frames = resample_poses(*poses, fps, w.clip.fps);
        w.clip.frame_count = static_cast<int64_t>(frames.size());
        REACHDB_TRY(write_clip(dir / w.clip.file, s.format, s.preset, s.bvh_root_offset,
                               humanoid_skeleton_of(*clip), frames, w.clip.fps));
        return w;
    }
    // Any other skeleton: its own joints and every channel (position channels
    // below the root too), in the file's own axes.
    RigClip rig = bvh_rig_clip(*clip);
    rig.frames = resample_rig_frames(rig.frames, fps, w.clip.fps);
    rig.fps = w.clip.fps;
    w.clip.frame_count = static_cast<int64_t>(rig.frames.size());
    w.clip.axes_unknown = true;
    if (const Status valid = rig.validate(); !valid) {
        w.skip_reason = cat("imported skeleton cannot be written: ", valid.error().message);
        return w;
    }
    if (s.preset.root_joint && std::find(rig.rig.names.begin(), rig.rig.names.end(),
                                         kRootJointName) != rig.rig.names.end()) {
        w.skip_reason = cat("imported skeleton has a joint named '", kRootJointName,
                            "': the preset's root joint needs the name");
        return w;
    }
    REACHDB_TRY(write_clip(dir / w.clip.file, s.format, s.preset, s.bvh_root_offset, rig));
    return w;
}

// duration_s: the clip stretched onto this duration (a time-normalised blend
// space), else at its own.
Result<WrittenClip> write_generated(db::Library& lib, const db::MotionSummary& m,
                                    const ExportSettings& s, const fs::path& dir,
                                    std::optional<double> duration_s) {
    REACHDB_ASSIGN_OR_RETURN(auto stored, db::read_motion(lib, m.id));
    // On a character: re-solved on its proportions, its metrics measured there.
    const Motion motion =
        s.character ? on_character(*s.character, stored.record.motion) : stored.record.motion;
    auto poses = motion_poses(motion);
    if (!poses) return Error{cat("motion ", m.id, ": ", poses.error().message), poses.error().kind};
    auto skeleton = make_skeleton(motion.params.height_m);
    if (!skeleton)
        return Error{cat("motion ", m.id, ": ", skeleton.error().message), skeleton.error().kind};
    WrittenClip w;
    w.clip.file = file_name(reach_clip_stem(m.id, m.height_m, m.velocity_mps, m.goal_ws), s.format);
    w.clip.skeleton = written_skeleton(kJointCount, true, s);
    w.clip.fps = s.fps.value_or(motion.fps);
    const std::vector<Pose> frames =
        duration_s ? resample_to_count(
                         *poses, static_cast<size_t>(std::llround(*duration_s * w.clip.fps)) + 1)
                   : resample_poses(*poses, motion.fps, w.clip.fps);
    w.clip.frame_count = static_cast<int64_t>(frames.size());
    w.clip.units = clip_units(s.format, s.preset);
    if (s.character) {
        w.metrics = motion.metrics;
        w.clip.skeleton = {s.character->proxy.rig.bone_count(), kCharacterJointNames};
        REACHDB_TRY(write_character_clip(dir / w.clip.file, s.format, s.preset, *s.character,
                                         frames, w.clip.fps));
        return w;
    }
    REACHDB_TRY(write_clip(dir / w.clip.file, s.format, s.preset, s.bvh_root_offset, *skeleton,
                           frames, w.clip.fps));
    return w;
}

// The manifest fields a clip takes from its library row.
void describe(ManifestClip& c, db::Library& lib, const db::MotionSummary& m,
              std::map<int64_t, std::string>& model_names) {
    if (m.model_id) {
        auto it = model_names.find(*m.model_id);
        if (it == model_names.end()) {
            auto rec = db::read_model(lib, *m.model_id);
            it = model_names.emplace(*m.model_id, rec ? rec->name : std::string()).first;
        }
        c.model = ManifestModel{*m.model_id, it->second};
    }
    c.motion_id = m.id;
    c.source = source_name(m.source);
    c.sweep_id = m.sweep_id;
    c.seed = m.seed;
    c.height_m = m.height_m;
    c.velocity_mps = m.velocity_mps;
    c.goal_ws = m.goal_ws;
    c.goal_rot = m.goal_rot;
    c.duration_s = m.duration_s;
    c.metrics = m.metrics;
}

std::vector<ManifestSweep> sweeps_of(db::Library& lib, const std::vector<ManifestClip>& clips) {
    std::set<int64_t> ids;
    for (const ManifestClip& c : clips)
        if (c.sweep_id) ids.insert(*c.sweep_id);
    std::vector<ManifestSweep> out;
    for (int64_t id : ids) {
        auto sweep = unwrap(db::read_sweep(lib, id));
        out.push_back({id, sweep.name, sweep.description, sweep.config_json});
    }
    return out;
}

// The motions that have every axis's parameter; the others (imported clips)
// are skipped with the reason.
std::vector<db::MotionSummary> with_blend_parameters(const std::vector<db::MotionSummary>& rows,
                                                     std::span<const BlendAxis> axes,
                                                     std::vector<ManifestSkipped>& skipped) {
    std::vector<db::MotionSummary> out;
    for (const db::MotionSummary& m : rows) {
        const auto missing = std::find_if(axes.begin(), axes.end(), [&](BlendAxis a) {
            return !std::isfinite(axis_value(a, m));
        });
        if (missing == axes.end()) {
            out.push_back(m);
            continue;
        }
        skipped.push_back(
            {m.id, std::string(source_name(m.source)),
             cat("no ", axis_name(*missing),
                 " value for the blend space (imported clips have no reach parameters)")});
    }
    return out;
}

void run_export(const ExportOptions& o, const MotionFilterOptions& filters) {
    const ExportSettings settings = to_settings(o);
    const fs::path out(o.out);
    if (fs::exists(out) && !fs::is_directory(out))
        fail(Error{cat("--out '", o.out, "' is a file: valid is a folder (created when missing)")});
    auto lib = unwrap(db::Library::open(o.library, {.access = db::Access::kReadOnly}));
    const std::vector<db::MotionSummary> rows =
        unwrap(select_motions(lib, o.ids, filters, "export", std::cin));
    ExportManifest manifest;
    // The blend spaces are laid out, or refused, before anything is written.
    const std::vector<db::MotionSummary> motions =
        with_blend_parameters(rows, settings.blend_axes, manifest.skipped);
    std::vector<BlendSpace> spaces;
    std::vector<size_t> space_of(motions.size());
    if (!settings.blend_axes.empty())
        spaces = unwrap(split_blend_spaces(settings.blend_axes, motions));
    for (size_t s = 0; s < spaces.size(); ++s)
        for (size_t c : spaces[s].clips) space_of[c] = s;
    std::vector<std::string> clip_files(motions.size());
    auto created = StagedFolder::create(out);
    if (!created) fail(Error{cat("--out ", created.error().message), created.error().kind});
    StagedFolder folder = std::move(created).value();  // removed again on any failure below

    std::vector<std::string> files;
    std::map<int64_t, std::string> model_names;
    ProgressLine progress(static_cast<int64_t>(motions.size()), 0, "clips", o.quiet);
    for (size_t i = 0; i < motions.size(); ++i) {
        progress.update(static_cast<int64_t>(i));
        const db::MotionSummary& m = motions[i];
        const BlendSpace* space = spaces.empty() ? nullptr : &spaces[space_of[i]];
        std::optional<double> duration_s;
        if (space && settings.normalize_time) duration_s = space->mean_duration_s;
        WrittenClip w =
            unwrap(m.source == MotionSource::kImported
                       ? write_imported(lib, m, settings, folder.staging())
                       : write_generated(lib, m, settings, folder.staging(), duration_s));
        if (w.skip_reason) {
            manifest.skipped.push_back({m.id, std::string(source_name(m.source)), *w.skip_reason});
            std::cerr << "reachdb: motion " << m.id << " skipped: " << *w.skip_reason << "\n";
            continue;
        }
        describe(w.clip, lib, m, model_names);
        if (w.metrics) w.clip.metrics = *w.metrics;
        if (space) {
            for (BlendAxis a : settings.blend_axes)
                w.clip.blend_coordinates.push_back(axis_value(a, m));
            w.clip.blend_space = space->name;
        }
        files.push_back(w.clip.file);
        clip_files[i] = w.clip.file;
        if (settings.preset.godot_import && settings.format != ExportFormat::kBvh) {
            w.clip.import_settings = w.clip.file + kGodotImportExtension;
            check(write_file_atomic(folder.staging() / w.clip.import_settings,
                                    godot_import_settings(w.clip.fps)));
            files.push_back(w.clip.import_settings);
        }
        manifest.clips.push_back(std::move(w.clip));
    }
    progress.update(static_cast<int64_t>(motions.size()), {}, true);
    progress.finish();

    manifest.created_at = db::utc_timestamp();
    manifest.library = o.library;
    manifest.clip_format = format_name(settings.format);
    manifest.preset = settings.preset.name;
    manifest.preset_note = settings.preset.note;
    manifest.units = clip_units(settings.format, settings.preset);
    manifest.fps = settings.fps;
    manifest.sweeps = sweeps_of(lib, manifest.clips);
    if (settings.character) manifest.character = settings.character->manifest;
    if (!settings.blend_axes.empty())
        manifest.blend_space =
            blend_space_json(settings.blend_axes, spaces, clip_files, settings.normalize_time);
    check(write_file_atomic(folder.staging() / kManifestName,
                            json_text(manifest_json(manifest)) + "\n"));
    files.push_back(kManifestName);  // last: a manifest means every clip is there
    check(folder.publish(files, o.force));
    ResultOutput result(o.json);
    result.fields() = {{"out", out.string()},
                       {"manifest", (out / kManifestName).string()},
                       {"format", format_name(settings.format)},
                       {"clips", manifest.clips.size()},
                       {"blend_spaces", spaces.size()},
                       {"skipped", manifest.skipped.size()}};
    if (o.json) return result.finish();
    std::cout << "reachdb: exported " << manifest.clips.size() << " "
              << format_name(settings.format) << " clips";
    if (!spaces.empty())
        std::cout << " in " << spaces.size() << " blend space" << (spaces.size() == 1 ? "" : "s");
    std::cout << " and " << kManifestName << " to " << out.string();
    if (!manifest.skipped.empty())
        std::cout << " (" << manifest.skipped.size() << " skipped, see the manifest)";
    std::cout << "\n";
}

}  // namespace

void add_export_command(CLI::App& app) {
    auto* cmd =
        app.add_subcommand("export", "Export motions as BVH, FBX or glb clips with a manifest");
    auto o = std::make_shared<ExportOptions>();
    cmd->add_option("library", o->library, "Library file")->required();
    cmd->add_option("--format", o->format, "Clip format: bvh, fbx or glb")->required();
    cmd->add_option("--out", o->out, "Output folder (created when missing)")->required();
    cmd->add_option("--ids", o->ids, "Motion ids (commas or spaces; - reads them from stdin)");
    cmd->add_option("--preset", o->preset, "Target tool: blender, unity, unreal or godot");
    cmd->add_option("--fps", o->fps, "Resample every clip to this frame rate");
    cmd->add_option("--blend-space", o->blend_space,
                    "1 to 3 axes among height, velocity, goal.x, goal.y, goal.z, duration");
    cmd->add_option("--bvh-root-offset", o->bvh_root_offset,
                    "BVH root OFFSET: zero (every reader agrees) or rest (the rest Hips)")
        ->capture_default_str();
    cmd->add_flag("--normalize-time", o->normalize_time,
                  "Resample the clips of each blend space to its mean duration (engines that "
                  "blend at absolute time, Godot 3)");
    cmd->add_flag("--force", o->force, "Replace files of the same names in --out");
    cmd->add_flag("--quiet", o->quiet, "No progress lines");
    add_json_flag(cmd, o->json);
    add_character_options(cmd, o->character);
    auto filters = add_motion_filter_options(cmd);
    cmd->callback([o, filters] { run_export(*o, *filters); });
}

}  // namespace reachdb::cli
