#include "cli/character_clip.hpp"

#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "cli/command_failed.hpp"
#include "core/nn/character_resolve.hpp"
#include "core/text.hpp"
#include "db/sha256.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/bvh_rig.hpp"
#include "exporters/character_reader.hpp"
#include "exporters/fbx_writer.hpp"
#include "exporters/gltf_writer.hpp"
#include "exporters/mapping_file.hpp"

namespace reachdb::cli {

namespace {

std::string file_sha256(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in.good() && !in.eof()) fail(io_error(cat(printable(path), ": cannot be read")));
    return db::sha256_hex(bytes.str());
}

// The clip on the character's own bones: its rig, one frame per pose.
RigClip character_rig_clip(const LoadedCharacter& c, std::span<const Pose> poses, double fps) {
    const CharacterRig& rig = c.proxy.rig;
    RigClip clip;
    clip.rig.names = rig.names;
    clip.rig.parents = rig.parents;
    clip.rig.rest_offset_m = rig.rest_translation_m;
    clip.rig.rest_rotation = rig.rest_rotation;
    clip.fps = fps;
    clip.mesh = c.mesh;
    for (const Pose& pose : poses) {
        RigFrame f;
        for (const RigTransform& t : character_pose(c.proxy, pose)) {
            f.translation_m.push_back(t.translation_m);
            f.rotation.push_back(t.rotation);
        }
        clip.frames.push_back(std::move(f));
    }
    return clip;
}

// The file's mesh (with a bind transform per bone, as read_character gives
// it) turned into reachdb's axes with the rig.
std::optional<SkinnedMesh> in_reachdb_axes(std::optional<SkinnedMesh> mesh,
                                           const RigTransform& to_reachdb) {
    if (!mesh) return mesh;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = to_reachdb.rotation.toRotationMatrix();
    t.translation() = to_reachdb.translation_m;
    for (Vec3& p : mesh->position_m) p = t * p;
    for (Vec3& n : mesh->normal) n = to_reachdb.rotation * n;
    for (Eigen::Isometry3d& b : mesh->bind_ws) b = t * b;
    return mesh;
}

}  // namespace

CLI::Option* add_character_options(CLI::App* cmd, CharacterCli& o) {
    CLI::Option* c = cmd->add_option(
        "--character", o.file,
        "Write the clips on this character's skeleton (.fbx, .glb, .gltf, .bvh, .dae), the reach "
        "re-solved on its proportions (docs/retarget.md)");
    cmd->add_option("--mapping", o.mapping,
                    "JSON file of reachdb joint names to the character's bone names, over the "
                    "mapping found by name")
        ->needs(c);
    cmd->add_option("--reach-point", o.reach_point,
                    "Point of the character's hand that meets the goal: palm, hand-end")
        ->needs(c)
        ->capture_default_str();
    return c;
}

std::optional<LoadedCharacter> load_character(const CharacterCli& cli) {
    if (cli.file.empty()) return std::nullopt;
    const ReachPoint point = unwrap(parse_reach_point(cli.reach_point));
    std::vector<MappingOverride> overrides;
    if (!cli.mapping.empty()) overrides = unwrap(read_mapping_file(cli.mapping));
    Character file = unwrap(read_character(cli.file));
    const CharacterRig& rig = file.rig;
    auto mapping = map_joints(rig, overrides);
    if (!mapping) fail(Error{cat(printable(cli.file), ": ", mapping.error().message)});
    auto proxy = make_character_proxy(rig, *mapping, point);
    if (!proxy) fail(Error{cat(printable(cli.file), ": ", proxy.error().message)});
    // On stderr, before anything is written: stdout keeps the results (--json).
    std::cerr << printable(cli.file) << ": " << rig.bone_count() << " bones, "
              << proxy->skeleton.height_m << " m tall\n"
              << mapping_table(rig, *mapping);
    std::optional<SkinnedMesh> mesh = in_reachdb_axes(std::move(file.mesh), proxy->to_reachdb);
    LoadedCharacter c{std::move(*proxy), std::move(mesh), {}};
    ManifestCharacter& m = c.manifest;
    m.file = cli.file;
    m.sha256 = file_sha256(cli.file);
    m.mapping_file = cli.mapping;
    m.convention = mapping->convention;
    m.reach_point = reach_point_name(point);
    m.height_m = c.proxy.skeleton.height_m;
    for (int j = 0; j < kJointCount; ++j) {
        const int b = mapping->bone[j];
        m.joints.emplace_back(kJointNames[j], b >= 0 ? rig.names[std::size_t(b)] : "");
    }
    return c;
}

Motion on_character(const LoadedCharacter& character, const Motion& motion) {
    return unwrap(nn::resolve_on_character(motion, character.proxy.skeleton));
}

void report_character(const LoadedCharacter& character, const Motion& on, ResultOutput& out) {
    const MotionMetrics& m = on.metrics;
    out.line(cat("on ", printable(character.manifest.file), ": hand to goal ",
                 m.hand_position_error_m * 1000, " mm, rotation ",
                 rad_to_deg(m.hand_rotation_error_rad), " deg, foot slide ",
                 m.max_foot_slide_m * 1000, " mm, joint-range excess ",
                 rad_to_deg(m.limit_violation_rad), " deg"));
    out.fields()["character"] = {{"file", printable(character.manifest.file)},
                                 {"convention", character.manifest.convention},
                                 {"height_m", character.manifest.height_m},
                                 {"hand_position_m", m.hand_position_error_m},
                                 {"hand_rotation_rad", m.hand_rotation_error_rad},
                                 {"foot_slide_m", m.max_foot_slide_m},
                                 {"limit_violation_rad", m.limit_violation_rad}};
}

Status write_character_clip(const std::filesystem::path& path, ExportFormat format,
                            const ExportPreset& preset, const LoadedCharacter& character,
                            std::span<const Pose> poses, double fps) {
    const RigClip clip = character_rig_clip(character, poses, fps);
    switch (format) {
        case ExportFormat::kBvh: {
            const BvhUnits units = preset.bvh_units == LengthUnit::kMetres ? BvhUnits::kMetres
                                                                           : BvhUnits::kCentimetres;
            // The hips bone's position channels hold its whole translation; its
            // OFFSET 0 0 0, as the top joints', so that readers that add OFFSET
            // and channels (three.js) agree with those that replace (docs/bvh.md).
            RigClip bvh = clip;
            bvh.rig.rest_offset_m[std::size_t(character.proxy.mapping.bone[kHips])] = Vec3::Zero();
            return write_file_atomic(path, format_bvh(rig_bvh_clip(bvh, units)));
        }
        case ExportFormat::kFbx: {
            FbxOptions fo;
            fo.units = preset.fbx_units == LengthUnit::kMetres ? FbxUnits::kMetres
                                                               : FbxUnits::kCentimetres;
            fo.clip_name = path.stem().string();
            fo.with_mesh = clip.mesh.has_value();
            return write_fbx(path, clip, fo);
        }
        case ExportFormat::kGlb: {
            GltfOptions go;
            go.clip_name = path.stem().string();
            go.with_mesh = clip.mesh.has_value();
            return write_glb(path, clip, go);
        }
    }
    return Error{"unknown clip format"};
}

}  // namespace reachdb::cli
