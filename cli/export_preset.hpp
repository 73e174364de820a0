#pragma once
// What `reachdb export --preset` sets for a target tool: length unit, frame
// rate and rig options, from each tool's documented import conventions
// (sources in docs/export.md). Axes are not a choice: every writer writes
// Y up, +Z forward, right-handed, and states it in the file (FBX
// GlobalSettings, glTF's fixed frame, BVH by convention), so importers convert.
#include <optional>
#include <string>
#include <string_view>

#include "core/result.hpp"

namespace reachdb::cli {

enum class ExportFormat { kBvh, kFbx, kGlb };
std::string_view format_name(ExportFormat format);
// "unknown format 'x': valid are bvh, fbx, glb" for anything else.
Result<ExportFormat> parse_format(std::string_view name);

enum class LengthUnit { kCentimetres, kMetres };
std::string_view unit_name(LengthUnit unit);  // "cm", "m"
double metres_per_unit(LengthUnit unit);

struct ExportPreset {
    std::string name;  // "blender", "unity", "unreal", "godot"
    LengthUnit bvh_units = LengthUnit::kCentimetres;
    LengthUnit fbx_units = LengthUnit::kCentimetres;  // glb is always metres (glTF 2.0 section 3.4)
    std::optional<double> fps;  // resample to this rate; nullopt keeps each motion's
    bool body_mesh = false;     // skinned capsule body in FBX and glb (Unreal: its Skeleton)
    bool root_joint = false;    // ground-level "root" joint for root motion
    bool godot_import = false;  // a Godot `.import` sidecar beside each FBX and glb clip
    std::string note;           // one line for the manifest: how to import
};

// The defaults without a preset: BVH and FBX in centimetres (their common
// convention), each motion's own frame rate, no mesh, no root joint.
ExportPreset default_preset();
// "unknown preset 'x': valid are blender, unity, unreal, godot" for anything else.
Result<ExportPreset> find_preset(std::string_view name);

}  // namespace reachdb::cli
