// reachdb export: motions of a library as BVH, FBX or glb clips with a
// manifest.json (and optionally a blend-space layout), selected by the
// query filters or by id (docs/export.md).
//
// Atomic: every file is written into a temporary folder inside --out, then
// renamed into --out, manifest.json last; any failure removes the
// temporary folder, so --out never holds a clip of a failed run, and a
// manifest only when every clip it lists is there.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "cli/blend_space.hpp"
#include "cli/commands.hpp"
#include "cli/export_preset.hpp"
#include "cli/motion_filter_options.hpp"
#include "core/skeleton.hpp"
#include "core/text.hpp"
#include "db/catalog.hpp"
#include "db/imported_clip.hpp"
#include "db/library.hpp"
#include "db/motion_store.hpp"
#include "db/provenance.hpp"
#include "db/query.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/bvh.hpp"
#include "exporters/export_rig.hpp"
#include "exporters/fbx_writer.hpp"
#include "exporters/gltf_writer.hpp"
#include "exporters/motion_poses.hpp"

namespace reachdb::cli {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

constexpr const char* kManifestName = "manifest.json";
constexpr int kManifestVersion = 1;
// Test hook: fail after writing this many clips, to check that a failed
// export leaves nothing behind (tests/export_cli).
constexpr const char* kFailAfterEnv = "REACHDB_EXPORT_FAIL_AFTER_CLIPS";
// An imported file is in metres when its offsets read as metres match the
// stored ones (stored in metres) to this relative error; else centimetres.
constexpr double kUnitMatchRelTolerance = 1e-3;
// BVH stores 1 / fps as Frame Time with 10 significant digits: a rate this
// close to a whole number is that number (30.000000003 is 30).
constexpr double kWholeFpsTolerance = 1e-6;

struct ExportOptions {
    std::string library;
    std::string format;
    std::string out;
    std::vector<std::string> ids;
    std::string preset, blend_space, fps;
    bool force = false;
};

struct ExportSettings {
    ExportFormat format = ExportFormat::kBvh;
    ExportPreset preset = default_preset();
    std::optional<double> fps;
    std::vector<BlendAxis> blend_axes;
};

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json world_axes() {
    return {{"up", "+Y"}, {"forward", "+Z"}, {"left", "+X"}, {"handedness", "right"}};
}

// "--ids 3,4 -": ids separated by commas or whitespace, "-" reads stdin.
std::vector<int64_t> parse_ids(const std::vector<std::string>& args) {
    std::vector<std::string> tokens;
    for (const std::string& a : args) {
        if (a == "-") {
            std::string t;
            while (std::cin >> t) tokens.push_back(t);
            continue;
        }
        size_t start = 0;
        while (start <= a.size()) {
            const size_t comma = std::min(a.find(',', start), a.size());
            if (comma > start) tokens.push_back(a.substr(start, comma - start));
            start = comma + 1;
        }
    }
    std::vector<int64_t> ids;
    for (const std::string& t : tokens) {
        int64_t v = 0;
        auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || end != t.data() + t.size() || v < 1)
            throw UsageError(
                cat("--ids: '", t,
                    "' is not a motion id: valid are positive integers, or - to read stdin"));
        ids.push_back(v);
    }
    if (ids.empty())
        throw UsageError("--ids: no motion ids given (valid: ids, or - to read them from stdin)");
    return ids;
}

ExportSettings to_settings(const ExportOptions& o) {
    ExportSettings s;
    auto format = parse_format(o.format);
    if (!format) throw UsageError(format.error().message);
    s.format = *format;
    if (!o.preset.empty()) {
        auto preset = find_preset(o.preset);
        if (!preset) throw UsageError(preset.error().message);
        s.preset = *preset;
    }
    s.fps = s.preset.fps;
    if (!o.fps.empty()) {
        char* end = nullptr;
        const double fps = std::strtod(o.fps.c_str(), &end);
        if (end != o.fps.c_str() + o.fps.size() || !std::isfinite(fps) || fps <= 0 ||
            fps > kMaxExportFps)
            throw UsageError(cat("--fps '", o.fps,
                                 "' is not a frame rate: valid are numbers in (0, ", kMaxExportFps,
                                 "]"));
        s.fps = fps;
    }
    if (!o.blend_space.empty()) {
        auto axes = parse_blend_axes(o.blend_space);
        if (!axes) throw UsageError(axes.error().message);
        s.blend_axes = *axes;
    }
    return s;
}

std::vector<db::MotionSummary> select_motions(db::Library& lib, const ExportOptions& o,
                                              const MotionFilterOptions& filters) {
    auto query = to_query(filters);
    if (!query) throw UsageError(query.error().message);
    if (o.ids.empty()) {
        auto rows = db::run_query(lib, *query);
        if (!rows) throw UsageError(rows.error().message);
        if (rows->empty()) throw UsageError("no motions match the filters: nothing to export");
        return std::move(*rows);
    }
    // Each id through the same query, so ids and filters combine (both must hold).
    std::vector<db::MotionSummary> out;
    std::set<int64_t> seen;
    for (int64_t id : parse_ids(o.ids)) {
        if (!seen.insert(id).second) continue;
        db::Query q = *query;
        q.ranges.push_back({db::QueryField::kId, static_cast<double>(id), static_cast<double>(id)});
        auto rows = db::run_query(lib, q);
        if (!rows) throw UsageError(rows.error().message);
        if (rows->empty())
            throw UsageError(
                cat("--ids: motion ", id, " is not in the library or does not match the filters"));
        out.push_back(rows->front());
    }
    return out;
}

std::string extension(ExportFormat f) { return cat(".", format_name(f)); }

// reach_000042_h1.80_v1.20_g+0.35+1.10+0.45.fbx: id, height, velocity, goal.
std::string clip_file_name(const db::MotionSummary& m, ExportFormat f) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "reach_%06lld_h%.2f_v%.2f_g%+.2f%+.2f%+.2f",
                  static_cast<long long>(m.id), m.height_m, m.velocity_mps, m.goal_ws.x(),
                  m.goal_ws.y(), m.goal_ws.z());
    return buf + extension(f);
}

// imported_000007_walk.bvh: id and the original file's stem (safe characters only).
std::string imported_file_name(int64_t id, const std::string& original, ExportFormat f) {
    std::string stem = fs::path(original).stem().string();
    for (char& c : stem)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
    char buf[32];
    std::snprintf(buf, sizeof buf, "imported_%06lld", static_cast<long long>(id));
    return cat(buf, stem.empty() ? "" : "_", stem.substr(0, 60), extension(f));
}

// Poses resampled from fps_in to fps_out over the same span (the last frame
// at the nearest whole frame of fps_out): roots lerped, rotations slerped.
std::vector<Pose> resample(const std::vector<Pose>& in, double fps_in, double fps_out) {
    if (in.size() < 2 || fps_in == fps_out) return in;
    const double span_s = static_cast<double>(in.size() - 1) / fps_in;
    const auto count = static_cast<size_t>(std::llround(span_s * fps_out)) + 1;
    std::vector<Pose> out(count);
    for (size_t i = 0; i < count; ++i) {
        const double src =
            std::min(static_cast<double>(i) / fps_out * fps_in, static_cast<double>(in.size() - 1));
        const auto k = std::min(static_cast<size_t>(src), in.size() - 2);
        const double a = src - static_cast<double>(k);
        out[i].root_ws = (1 - a) * in[k].root_ws + a * in[k + 1].root_ws;
        for (int j = 0; j < kJointCount; ++j) {
            Quat q = in[k].local[j].slerp(a, in[k + 1].local[j]).normalized();
            if (q.w() < 0) q.coeffs() = -q.coeffs();
            out[i].local[j] = q;
        }
    }
    return out;
}

struct WrittenClip {
    std::string file;
    std::optional<std::string> skip_reason;  // set: nothing written, and why
    double fps = 0;
    int64_t frame_count = 0;
    json units, axes;
};

Status write_poses(const fs::path& path, const Skeleton& skeleton, const std::vector<Pose>& poses,
                   double fps, const ExportSettings& s, const std::string& clip_name,
                   WrittenClip& w) {
    w.fps = fps;
    w.frame_count = static_cast<int64_t>(poses.size());
    w.axes = world_axes();
    switch (s.format) {
        case ExportFormat::kBvh: {
            const BvhUnits units = s.preset.bvh_units == LengthUnit::kMetres
                                       ? BvhUnits::kMetres
                                       : BvhUnits::kCentimetres;
            w.units = unit_name(s.preset.bvh_units);
            return write_file_atomic(path, format_bvh(humanoid_clip(skeleton, poses, fps, units)));
        }
        case ExportFormat::kFbx: {
            FbxOptions fo;
            fo.units = s.preset.fbx_units == LengthUnit::kMetres ? FbxUnits::kMetres
                                                                 : FbxUnits::kCentimetres;
            fo.clip_name = clip_name;
            fo.with_mesh = s.preset.fbx_mesh;
            fo.with_root_joint = s.preset.root_joint;
            w.units = unit_name(s.preset.fbx_units);
            return write_fbx(path, skeleton, poses, fps, fo);
        }
        case ExportFormat::kGlb: {
            GltfOptions go;
            go.clip_name = clip_name;
            go.with_root_joint = s.preset.root_joint;
            w.units = "m";
            return write_glb(path, skeleton, poses, fps, go);
        }
    }
    return Error{"unknown export format"};
}

// The humanoid skeleton an imported clip of our 22 joints describes: its own
// offsets and end sites (the rest of the skeleton, heel and toe, from the
// standard humanoid, which the writers do not use for joints).
Skeleton imported_humanoid_skeleton(const BvhClip& clip) {
    Skeleton s = *make_skeleton(1.75);
    for (size_t i = 0; i < clip.joints.size(); ++i) {
        const int j = joint_index(clip.joints[i].name);
        if (j < 0) continue;
        s.offset_ls[j] = clip.joints[i].offset * clip.metres_per_unit;
        if (clip.joints[i].end_site)
            s.end_site_ls[j] = *clip.joints[i].end_site * clip.metres_per_unit;
    }
    return s;
}

Result<WrittenClip> write_imported(db::Library& lib, const db::MotionSummary& m,
                                   const ExportSettings& s, const fs::path& dir) {
    auto file = db::read_imported_file(lib, m.id);
    if (!file) return file.error();
    WrittenClip w;
    w.file = imported_file_name(m.id, file->file_name, s.format);
    auto clip = parse_bvh(file->bytes, 0.01);
    if (!clip)
        return Error{
            cat("motion ", m.id, ": stored file ", file->file_name, ": ", clip.error().message)};
    // The import unit is not stored: the stored offsets (metres) tell it.
    auto skel = db::read_skeleton(lib, m.skeleton_id);
    if (!skel) return skel.error();
    for (size_t i = 0; i < clip->joints.size() && i < skel->offsets_m.size(); ++i) {
        const double file_units = clip->joints[i].offset.norm();
        if (file_units == 0) continue;
        if (std::abs(skel->offsets_m[i].norm() / file_units - 1.0) < kUnitMatchRelTolerance)
            clip->metres_per_unit = 1.0;
        break;
    }
    w.units = clip->metres_per_unit == 1.0 ? "m" : "cm";
    w.fps = 1.0 / clip->frame_time_s;
    if (std::abs(w.fps - std::round(w.fps)) < kWholeFpsTolerance) w.fps = std::round(w.fps);
    w.frame_count = static_cast<int64_t>(clip->frames.size());
    if (s.format == ExportFormat::kBvh) {
        // Written back as imported, byte for byte: no unit, axis or rate change.
        w.axes = nullptr;
        REACHDB_TRY(write_file_atomic(dir / w.file, file->bytes));
        return w;
    }
    auto poses = humanoid_poses(*clip);
    if (!poses) {
        w.skip_reason = cat("imported clip is not the reachdb 22-joint humanoid (",
                            poses.error().message, "): only BVH export keeps it");
        return w;
    }
    const double fps = s.fps.value_or(w.fps);
    const std::vector<Pose> frames = resample(*poses, w.fps, fps);
    const std::string name = fs::path(w.file).stem().string();
    REACHDB_TRY(
        write_poses(dir / w.file, imported_humanoid_skeleton(*clip), frames, fps, s, name, w));
    return w;
}

Result<WrittenClip> write_generated(db::Library& lib, const db::MotionSummary& m,
                                    const ExportSettings& s, const fs::path& dir) {
    auto stored = db::read_motion(lib, m.id);
    if (!stored) return stored.error();
    const Motion& motion = stored->record.motion;
    auto poses = motion_poses(motion);
    if (!poses) return Error{cat("motion ", m.id, ": ", poses.error().message)};
    auto skeleton = make_skeleton(motion.params.height_m);
    if (!skeleton) return Error{cat("motion ", m.id, ": ", skeleton.error().message)};
    const double fps = s.fps.value_or(motion.fps);
    const std::vector<Pose> frames = resample(*poses, motion.fps, fps);
    WrittenClip w;
    w.file = clip_file_name(m, s.format);
    const std::string name = fs::path(w.file).stem().string();
    REACHDB_TRY(write_poses(dir / w.file, *skeleton, frames, fps, s, name, w));
    return w;
}

json metrics_json(const MotionMetrics& mm) {
    return {{"hand_position_error_m", number(mm.hand_position_error_m)},
            {"hand_rotation_error_rad", number(mm.hand_rotation_error_rad)},
            {"min_clearance_m", number(mm.min_clearance_m)},
            {"max_foot_slide_m", number(mm.max_foot_slide_m)},
            {"limit_violation_rad", number(mm.limit_violation_rad)},
            {"com_margin_m", number(mm.com_margin_m)},
            {"jerk_mps3", number(mm.jerk_mps3)},
            {"path_straightness", number(mm.path_straightness)}};
}

json clip_json(db::Library& lib, const db::MotionSummary& m, const WrittenClip& w,
               std::map<int64_t, std::string>& model_names) {
    json model = nullptr;
    if (m.model_id) {
        auto it = model_names.find(*m.model_id);
        if (it == model_names.end()) {
            auto rec = db::read_model(lib, *m.model_id);
            it = model_names.emplace(*m.model_id, rec ? rec->name : std::string()).first;
        }
        model = {{"id", *m.model_id}, {"name", it->second}};
    }
    json c;
    c["file"] = w.file;
    c["motion_id"] = m.id;
    c["source"] = source_name(m.source);
    c["model"] = model;
    c["sweep_id"] = m.sweep_id ? json(*m.sweep_id) : json(nullptr);
    c["seed"] = m.seed ? json(*m.seed) : json(nullptr);
    c["height_m"] = number(m.height_m);
    c["velocity_mps"] = number(m.velocity_mps);
    c["goal"] = {
        {"position_m", {number(m.goal_ws.x()), number(m.goal_ws.y()), number(m.goal_ws.z())}},
        {"rotation_wxyz",
         {number(m.goal_rot.w()), number(m.goal_rot.x()), number(m.goal_rot.y()),
          number(m.goal_rot.z())}}};
    c["duration_s"] = number(m.duration_s);
    c["fps"] = w.fps;
    c["frame_count"] = w.frame_count;
    c["units"] = w.units;
    c["axes"] = w.axes;
    c["metrics"] = metrics_json(m.metrics);
    return c;
}

json sweeps_json(db::Library& lib, const std::vector<db::MotionSummary>& rows) {
    std::set<int64_t> ids;
    for (const auto& m : rows)
        if (m.sweep_id) ids.insert(*m.sweep_id);
    json out = json::array();
    for (int64_t id : ids) {
        auto sweep = db::read_sweep(lib, id);
        if (!sweep) throw UsageError(sweep.error().message);
        json config = json::parse(sweep->config_json, nullptr, false);
        if (config.is_discarded()) config = sweep->config_json;
        out.push_back({{"id", id},
                       {"name", sweep->name},
                       {"description", sweep->description},
                       {"config", config}});
    }
    return out;
}

// Moves the files of the temporary folder into --out, manifest last; undoes
// the moves when one fails.
Status publish(const fs::path& tmp, const fs::path& out, const std::vector<std::string>& files,
               bool force) {
    if (!force)
        for (const std::string& f : files)
            if (fs::exists(out / f))
                return Error{cat("'", (out / f).string(),
                                 "' exists: export into an empty folder or pass --force")};
    std::vector<std::string> moved;
    for (const std::string& f : files) {
        std::error_code ec;
        fs::rename(tmp / f, out / f, ec);
        if (ec) {
            for (const std::string& back : moved) fs::rename(out / back, tmp / back, ec);
            return Error{cat("cannot move ", f, " into '", out.string(), "' (", ec.message(), ")")};
        }
        moved.push_back(f);
    }
    return Status::success();
}

void run_export(const ExportOptions& o, const MotionFilterOptions& filters) {
    const ExportSettings settings = to_settings(o);
    const fs::path out(o.out);
    if (fs::exists(out) && !fs::is_directory(out))
        throw UsageError(
            cat("--out '", o.out, "' is a file: valid is a folder (created when missing)"));
    auto lib = db::Library::open(o.library, {.access = db::Access::kReadOnly});
    if (!lib) throw UsageError(lib.error().message);
    std::vector<db::MotionSummary> rows = select_motions(*lib, o, filters);

    std::error_code ec;
    const bool created_out = !fs::exists(out);
    fs::create_directories(out, ec);
    if (ec) throw UsageError(cat("--out '", o.out, "' cannot be created (", ec.message(), ")"));
    std::string tmp_pattern = (out / ".reachdb-export-XXXXXX").string();
    if (!mkdtemp(tmp_pattern.data())) {
        if (created_out) fs::remove(out, ec);
        throw UsageError(cat("--out '", o.out, "' is not writable (", std::strerror(errno), ")"));
    }
    const fs::path tmp(tmp_pattern);
    auto fail = [&](const std::string& message) {
        fs::remove_all(tmp, ec);
        if (created_out) fs::remove(out, ec);  // only when still empty
        throw UsageError(message);
    };

    long fail_after = -1;
    if (const char* env = std::getenv(kFailAfterEnv)) fail_after = std::strtol(env, nullptr, 10);

    json clips = json::array(), skipped = json::array();
    std::vector<std::string> files;
    std::vector<std::vector<double>> coordinates;
    std::vector<db::MotionSummary> exported;
    std::map<int64_t, std::string> model_names;
    for (const db::MotionSummary& m : rows) {
        std::vector<double> coords;
        std::string missing;
        for (BlendAxis a : settings.blend_axes) {
            coords.push_back(axis_value(a, m));
            if (!std::isfinite(coords.back()) && missing.empty())
                missing = std::string(axis_name(a));
        }
        if (!missing.empty()) {
            skipped.push_back(
                {{"motion_id", m.id},
                 {"source", source_name(m.source)},
                 {"reason",
                  cat("no ", missing,
                      " value for the blend space (imported clips have no reach parameters)")}});
            continue;
        }
        if (fail_after >= 0 && static_cast<long>(files.size()) >= fail_after)
            fail(cat("forced failure after ", fail_after, " clips (", kFailAfterEnv, ")"));
        auto w = m.source == MotionSource::kImported ? write_imported(*lib, m, settings, tmp)
                                                     : write_generated(*lib, m, settings, tmp);
        if (!w) fail(w.error().message);
        if (w->skip_reason) {
            skipped.push_back({{"motion_id", m.id},
                               {"source", source_name(m.source)},
                               {"reason", *w->skip_reason}});
            std::cerr << "reachdb: motion " << m.id << " skipped: " << *w->skip_reason << "\n";
            continue;
        }
        json c = clip_json(*lib, m, *w, model_names);
        if (!coords.empty()) c["blend_coordinates"] = coords;
        clips.push_back(std::move(c));
        files.push_back(w->file);
        coordinates.push_back(std::move(coords));
        exported.push_back(m);
    }

    json manifest;
    manifest["format"] = "reachdb-export";
    manifest["version"] = kManifestVersion;
    manifest["created_at"] = db::utc_timestamp();
    manifest["library"] = o.library;
    manifest["clip_format"] = format_name(settings.format);
    manifest["preset"] = settings.preset.name.empty() ? json(nullptr) : json(settings.preset.name);
    manifest["preset_note"] =
        settings.preset.note.empty() ? json(nullptr) : json(settings.preset.note);
    manifest["units"] = settings.format == ExportFormat::kGlb ? "m"
                        : settings.format == ExportFormat::kFbx
                            ? unit_name(settings.preset.fbx_units)
                            : unit_name(settings.preset.bvh_units);
    manifest["axes"] = world_axes();
    manifest["fps"] = settings.fps ? json(*settings.fps) : json(nullptr);
    manifest["clips"] = std::move(clips);
    manifest["skipped"] = std::move(skipped);
    try {
        manifest["sweeps"] = sweeps_json(*lib, exported);
    } catch (const UsageError& e) {
        fail(e.what());
    }
    if (!settings.blend_axes.empty())
        manifest["blend_space"] =
            blend_space_json(blend_space_layout(settings.blend_axes, coordinates));
    if (auto s = write_file_atomic(tmp / kManifestName, manifest.dump(2) + "\n"); !s)
        fail(s.error().message);

    files.push_back(kManifestName);  // last: a manifest means every clip is there
    if (auto s = publish(tmp, out, files, o.force); !s) fail(s.error().message);
    fs::remove_all(tmp, ec);
    std::cout << "reachdb: exported " << files.size() - 1 << " " << format_name(settings.format)
              << " clips and " << kManifestName << " to " << out.string();
    if (!manifest["skipped"].empty())
        std::cout << " (" << manifest["skipped"].size() << " skipped, see the manifest)";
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
    cmd->add_flag("--force", o->force, "Replace files of the same names in --out");
    auto filters = add_motion_filter_options(cmd);
    cmd->callback([o, filters] { run_export(*o, *filters); });
}

}  // namespace reachdb::cli
