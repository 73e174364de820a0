#pragma once
// The Godot 3 import settings written beside a glb or FBX clip
// (`CLIP.glb.import`, read by Godot's editor on its first scan of the
// file): the scene importer bakes animations at animation/fps = 15 by
// default and runs a keyframe optimizer, which move joints by centimetres;
// these settings bake at the clip's own rate with the optimizer off
// (docs/export.md, "Presets"; measured: docs/RESULTS.md, "Export").
#include <string>

namespace reachdb {

inline constexpr const char* kGodotImportExtension = ".import";

// The sidecar's text for a clip written at fps frames per second.
std::string godot_import_settings(double fps);

}  // namespace reachdb
