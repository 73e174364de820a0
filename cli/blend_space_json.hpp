#pragma once
// The manifest's "blend_space" object (docs/export.md, "Blend spaces";
// schemas/export-manifest.schema.json): the axes, each blend space with its
// clips, grid and triangles, and a setup note per engine that says how the
// engine synchronises clips of different lengths.
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "cli/blend_space.hpp"

namespace reachdb::cli {

// clip_files[i] is the file of motion i given to split_blend_spaces;
// time_normalized: every clip of a space was resampled to its mean duration.
nlohmann::ordered_json blend_space_json(std::span<const BlendAxis> axes,
                                        std::span<const BlendSpace> spaces,
                                        std::span<const std::string> clip_files,
                                        bool time_normalized);

}  // namespace reachdb::cli
