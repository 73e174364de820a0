#include "cli/export_preset.hpp"

#include "core/text.hpp"

namespace reachdb::cli {

std::string_view format_name(ExportFormat format) {
    switch (format) {
        case ExportFormat::kBvh:
            return "bvh";
        case ExportFormat::kFbx:
            return "fbx";
        case ExportFormat::kGlb:
            return "glb";
    }
    return "";
}

Result<ExportFormat> parse_format(std::string_view name) {
    for (ExportFormat f : {ExportFormat::kBvh, ExportFormat::kFbx, ExportFormat::kGlb})
        if (name == format_name(f)) return f;
    return Error{cat("unknown format '", name, "': valid are bvh, fbx, glb")};
}

std::string_view unit_name(LengthUnit unit) { return unit == LengthUnit::kMetres ? "m" : "cm"; }
double metres_per_unit(LengthUnit unit) { return unit == LengthUnit::kMetres ? 1.0 : 0.01; }

ExportPreset default_preset() { return ExportPreset{}; }

Result<ExportPreset> find_preset(std::string_view name) {
    // Sources for each choice: docs/export.md, "Presets".
    if (name == "blender")
        return ExportPreset{
            .name = "blender",
            .bvh_units = LengthUnit::kMetres,
            .fbx_units = LengthUnit::kMetres,
            .fps = 24.0,
            .note =
                "Blender: metres (scene unit scale 1), 24 fps (the default scene rate); "
                "BVH import scale 1.0, FBX/glTF import defaults"};
    if (name == "unity")
        return ExportPreset{
            .name = "unity",
            .bvh_units = LengthUnit::kMetres,
            .fbx_units = LengthUnit::kMetres,
            .fps = 30.0,
            .note =
                "Unity: FBX in metres (1 unit = 1 m, Convert Units on, Scale Factor 1); "
                "Rig: Humanoid; glb needs a glTF package (glTFast)"};
    if (name == "unreal")
        return ExportPreset{
            .name = "unreal",
            .bvh_units = LengthUnit::kCentimetres,
            .fbx_units = LengthUnit::kCentimetres,
            .fps = 30.0,
            .body_mesh = true,
            .root_joint = true,
            .note =
                "Unreal: FBX in centimetres (1 uu = 1 cm), skinned mesh and ground root "
                "joint so the first file makes the Skeleton asset; import the rest as "
                "animations onto it"};
    if (name == "godot")
        return ExportPreset{
            .name = "godot",
            .bvh_units = LengthUnit::kMetres,
            .fbx_units = LengthUnit::kMetres,
            .fps = 30.0,
            .godot_import = true,
            .note =
                "Godot 3: glb in metres (1 unit = 1 m); each clip's .import sidecar sets "
                "animation/fps to the clip's rate and the optimizer off (the defaults, 15 fps "
                "and the optimizer on, move joints by centimetres); keep it beside the clip"};
    return Error{cat("unknown preset '", name, "': valid are blender, unity, unreal, godot")};
}

}  // namespace reachdb::cli
