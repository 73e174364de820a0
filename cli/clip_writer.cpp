#include "cli/clip_writer.hpp"

#include <string>

#include "exporters/atomic_file.hpp"
#include "exporters/bvh.hpp"
#include "exporters/bvh_rig.hpp"
#include "exporters/fbx_writer.hpp"
#include "exporters/gltf_writer.hpp"
#include "exporters/humanoid_rig.hpp"

namespace reachdb::cli {

std::string_view clip_units(ExportFormat format, const ExportPreset& preset) {
    switch (format) {
        case ExportFormat::kBvh:
            return unit_name(preset.bvh_units);
        case ExportFormat::kFbx:
            return unit_name(preset.fbx_units);
        case ExportFormat::kGlb:
            return "m";
    }
    return "m";
}

Status write_clip(const std::filesystem::path& path, ExportFormat format,
                  const ExportPreset& preset, BvhRootOffset root_offset, const RigClip& clip) {
    const std::string clip_name = path.stem().string();
    switch (format) {
        case ExportFormat::kBvh: {
            const BvhUnits units = preset.bvh_units == LengthUnit::kMetres ? BvhUnits::kMetres
                                                                           : BvhUnits::kCentimetres;
            REACHDB_TRY(clip.validate());
            return write_file_atomic(path, format_bvh(rig_bvh_clip(clip, units, root_offset)));
        }
        case ExportFormat::kFbx: {
            FbxOptions fo;
            fo.units = preset.fbx_units == LengthUnit::kMetres ? FbxUnits::kMetres
                                                               : FbxUnits::kCentimetres;
            fo.clip_name = clip_name;
            fo.with_mesh = preset.body_mesh;
            fo.with_root_joint = preset.root_joint;
            return write_fbx(path, clip, fo);
        }
        case ExportFormat::kGlb: {
            GltfOptions go;
            go.clip_name = clip_name;
            go.with_root_joint = preset.root_joint;
            go.with_mesh = preset.body_mesh;
            return write_glb(path, clip, go);
        }
    }
    return Error{"unknown clip format"};
}

Status write_clip(const std::filesystem::path& path, ExportFormat format,
                  const ExportPreset& preset, BvhRootOffset root_offset, const Skeleton& skeleton,
                  std::span<const Pose> poses, double fps) {
    const bool with_mesh = preset.body_mesh && format != ExportFormat::kBvh;
    REACHDB_ASSIGN_OR_RETURN(const RigClip clip,
                             humanoid_rig_clip(skeleton, poses, fps, with_mesh));
    return write_clip(path, format, preset, root_offset, clip);
}

}  // namespace reachdb::cli
