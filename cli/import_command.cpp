// reachdb import: BVH clips of any skeleton into a library (source
// 'imported'), their hierarchy, channel values and original bytes kept.
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>

#include "cli/commands.hpp"
#include "cli/new_library_guard.hpp"
#include "cli/result_output.hpp"
#include "core/text.hpp"
#include "core/utf8.hpp"
#include "db/frame_blob.hpp"
#include "db/imported_clip.hpp"
#include "db/library.hpp"
#include "exporters/bvh.hpp"

namespace reachdb::cli {

namespace {

struct ImportOptions {
    std::string library = std::string(db::kDefaultLibraryPath);
    std::vector<std::string> files;
    std::string units = "cm";
    std::vector<std::string> tags;
    bool json = false;
};

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(Error{cat("file '", path, "' cannot be read")});
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The clip as the library stores it: hierarchy in metres, channel values as read.
db::ImportedClip to_imported(const BvhClip& clip, std::string name, std::string bytes,
                             const std::vector<std::string>& tags) {
    db::ImportedClip out;
    out.skeleton.kind = "bvh";
    for (const BvhJoint& j : clip.joints) {
        out.skeleton.joint_names.push_back(j.name);
        out.skeleton.joint_parents.push_back(j.parent);
        out.skeleton.offsets_m.push_back(j.offset * clip.metres_per_unit);
    }
    out.channel_count = clip.channel_count();
    for (const auto& frame : clip.frames)
        for (double v : frame) out.channel_values.push_back(db::to_float32(v));
    out.fps = 1.0 / clip.frame_time_s;
    out.duration_s =
        clip.frames.empty() ? 0.0 : static_cast<double>(clip.frames.size() - 1) * clip.frame_time_s;
    out.tags = tags;
    out.file = {std::move(name), "bvh", std::move(bytes)};
    return out;
}

void run_import(const ImportOptions& o) {
    NewLibraryGuard guard(o.library);
    auto lib = unwrap(db::Library::open(o.library, {.access = db::Access::kCreate}));
    ResultOutput out(o.json);
    nlohmann::ordered_json skipped = nlohmann::ordered_json::array();
    std::vector<db::ImportedClip> clips;
    for (const std::string& path : o.files) {
        std::string bytes = read_file(path);
        auto earlier = unwrap(db::find_imported(lib, bytes));
        if (earlier) {
            out.line(
                cat("reachdb: ", printable(path), " is already motion ", *earlier, ", skipped"));
            skipped.push_back({{"file", printable(path)}, {"motion", *earlier}});
            continue;
        }
        auto clip = parse_bvh(
            bytes, metres_per_unit(o.units == "m" ? BvhUnits::kMetres : BvhUnits::kCentimetres));
        if (!clip) fail(Error{cat(path, ": ", clip.error().message), clip.error().kind});
        for (const BvhJoint& j : clip->joints)
            if (auto s = check_utf8("joint name", j.name); !s)
                fail(Error{cat(path, ": ", s.error().message)});
        clips.push_back(to_imported(*clip, path, std::move(bytes), o.tags));
    }
    // All files in one transaction: a bad file imports none of them.
    auto ids = unwrap(db::import_clips(lib, clips));
    guard.keep();
    nlohmann::ordered_json imported = nlohmann::ordered_json::array();
    for (size_t i = 0; i < clips.size(); ++i) {
        const db::ImportedClip& c = clips[i];
        const int64_t frames =
            static_cast<int64_t>(c.channel_values.size()) / std::max(c.channel_count, 1);
        out.line(cat("reachdb: imported ", printable(c.file.file_name), " as motion ", ids[i], " (",
                     c.skeleton.joint_names.size(), " joints, ", frames, " frames at ", c.fps,
                     " fps)"));
        imported.push_back({{"file", printable(c.file.file_name)},
                            {"motion", ids[i]},
                            {"joints", c.skeleton.joint_names.size()},
                            {"frames", frames},
                            {"fps", c.fps}});
    }
    out.fields() = {
        {"library", printable(o.library)}, {"imported", imported}, {"skipped", skipped}};
    out.finish();
}

}  // namespace

void add_import_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("import", "Import BVH clips of any skeleton into a library");
    auto o = std::make_shared<ImportOptions>();
    cmd->add_option("library", o->library, "Library file (created when missing)")->required();
    cmd->add_option("files", o->files, "BVH files")->required()->check(CLI::ExistingFile);
    cmd->add_option("--units", o->units, "Length unit of the files")
        ->check(CLI::IsMember({"cm", "m"}))
        ->capture_default_str();
    cmd->add_option("--tag", o->tags, "Tag every imported clip (repeatable)")
        ->allow_extra_args(false);
    add_json_flag(cmd, o->json);
    cmd->callback([o] { run_import(*o); });
}

}  // namespace reachdb::cli
