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
#include "exporters/character_reader.hpp"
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

// BVH of any hierarchy: each bone's OFFSET its rest translation, rotations
// (ZXY) its local rotation whole (BVH has no rest rotation), position
// channels on the top bones and on the bone that carries the hips, whose
// OFFSET is then 0 0 0 so that readers that replace OFFSET by the channels
// (Blender, Assimp) and those that add them (three.js) agree (docs/bvh.md).
BvhClip character_bvh(const CharacterProxy& proxy, std::span<const Pose> poses, double fps,
                      BvhUnits units) {
    const CharacterRig& rig = proxy.rig;
    const double per_m = 1.0 / metres_per_unit(units);
    BvhClip clip;
    clip.metres_per_unit = metres_per_unit(units);
    clip.frame_time_s = 1.0 / fps;
    for (int b = 0; b < rig.bone_count(); ++b) {
        BvhJoint j;
        j.name = rig.names[std::size_t(b)];
        j.parent = rig.parents[std::size_t(b)];
        j.offset = rig.rest_translation_m[std::size_t(b)] * per_m;
        if (j.parent < 0 || b == proxy.mapping.bone[kHips]) {
            j.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
            j.offset = Vec3::Zero();
        }
        for (BvhChannel c :
             {BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation})
            j.channels.push_back(c);
        clip.joints.push_back(std::move(j));
    }
    std::vector<Vec3> previous(rig.names.size(), Vec3::Zero());
    for (std::size_t f = 0; f < poses.size(); ++f) {
        const std::vector<RigTransform> local = character_pose(proxy, poses[f]);
        std::vector<double> values;
        for (std::size_t b = 0; b < local.size(); ++b) {
            if (clip.joints[b].channels.size() == 6)
                for (int k = 0; k < 3; ++k) values.push_back(local[b].translation_m[k] * per_m);
            // R = Rz * Rx * Ry; the representative nearest the previous frame's.
            Vec3 zxy = local[b].rotation.toRotationMatrix().eulerAngles(2, 0, 1);
            const Vec3 flipped(zxy[0] + kPi, kPi - zxy[1], zxy[2] + kPi);
            auto unwrap_near = [&](Vec3 a) {
                for (int k = 0; k < 3; ++k)
                    a[k] -= 2 * kPi * std::round((a[k] - previous[b][k]) / (2 * kPi));
                return a;
            };
            const Vec3 a = unwrap_near(zxy), c = unwrap_near(flipped);
            zxy = f == 0 || (a - previous[b]).norm() <= (c - previous[b]).norm() ? a : c;
            previous[b] = zxy;
            for (int k = 0; k < 3; ++k) values.push_back(rad_to_deg(zxy[k]));
        }
        clip.frames.push_back(std::move(values));
    }
    return clip;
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
    const CharacterRig rig = unwrap(read_character(cli.file));
    auto mapping = map_joints(rig, overrides);
    if (!mapping) fail(Error{cat(printable(cli.file), ": ", mapping.error().message)});
    auto proxy = make_character_proxy(rig, *mapping, point);
    if (!proxy) fail(Error{cat(printable(cli.file), ": ", proxy.error().message)});
    std::cout << printable(cli.file) << ": " << rig.bone_count() << " bones, "
              << proxy->skeleton.height_m << " m tall\n"
              << mapping_table(rig, *mapping);
    LoadedCharacter c{std::move(*proxy), {}};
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

void report_character(const LoadedCharacter& character, const Motion& on) {
    const MotionMetrics& m = on.metrics;
    std::cout << "on " << printable(character.manifest.file) << ": hand to goal "
              << m.hand_position_error_m * 1000 << " mm, rotation "
              << rad_to_deg(m.hand_rotation_error_rad) << " deg, foot slide "
              << m.max_foot_slide_m * 1000 << " mm, joint-range excess "
              << rad_to_deg(m.limit_violation_rad) << " deg\n";
}

Status write_character_clip(const std::filesystem::path& path, ExportFormat format,
                            const ExportPreset& preset, const LoadedCharacter& character,
                            std::span<const Pose> poses, double fps) {
    switch (format) {
        case ExportFormat::kBvh: {
            const BvhUnits units = preset.bvh_units == LengthUnit::kMetres ? BvhUnits::kMetres
                                                                           : BvhUnits::kCentimetres;
            return write_file_atomic(path,
                                     format_bvh(character_bvh(character.proxy, poses, fps, units)));
        }
        case ExportFormat::kFbx:
        case ExportFormat::kGlb:
            break;
    }
    return unsupported_error(
        cat(format_name(format), " clips on a character are not written by this build: use .bvh"));
}

}  // namespace reachdb::cli
