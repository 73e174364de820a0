#pragma once
// One clip in a format and the units a preset sets (`reachdb export`, and
// `reachdb synth` with the default preset): on any rig, or on the reachdb
// humanoid (with the capsule body when the preset asks for a mesh).
#include <filesystem>
#include <span>
#include <string_view>

#include "cli/export_preset.hpp"
#include "core/pose.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"
#include "exporters/bvh.hpp"
#include "exporters/export_rig.hpp"

namespace reachdb::cli {

// The length unit a clip of `format` is written in: "cm" or "m" (glb always m).
std::string_view clip_units(ExportFormat format, const ExportPreset& preset);

// Writes the clip atomically (exporters/atomic_file.hpp); its name inside
// FBX and glb files is the file's stem; root_offset is for BVH only. FBX and
// glb carry the clip's mesh when the preset has body_mesh.
Status write_clip(const std::filesystem::path& path, ExportFormat format,
                  const ExportPreset& preset, BvhRootOffset root_offset, const RigClip& clip);

// The humanoid's poses as humanoid_rig_clip, then as above.
Status write_clip(const std::filesystem::path& path, ExportFormat format,
                  const ExportPreset& preset, BvhRootOffset root_offset, const Skeleton& skeleton,
                  std::span<const Pose> poses, double fps);

}  // namespace reachdb::cli
