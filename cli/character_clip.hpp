#pragma once
// `--character CHAR --mapping FILE --reach-point palm|hand-end` of
// `reachdb export` and `reachdb synth` (docs/retarget.md): the user's
// character read and mapped (the table printed), each motion re-solved on its
// proportions and written on its skeleton.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "cli/export_preset.hpp"
#include "cli/result_output.hpp"
#include "core/motion.hpp"
#include "core/retarget.hpp"
#include "exporters/export_manifest.hpp"
#include "exporters/skinned_mesh.hpp"

namespace reachdb::cli {

struct CharacterCli {
    std::string file, mapping, reach_point = "palm";
};

// The options on a subcommand; returns --character's option (for excludes).
CLI::Option* add_character_options(CLI::App* cmd, CharacterCli& o);

struct LoadedCharacter {
    CharacterProxy proxy;
    std::optional<SkinnedMesh> mesh;  // the character's skin, in reachdb's axes (proxy.rig's)
    ManifestCharacter manifest;       // file, SHA-256, mapping file, the mapping, reach point
};

// Reads, maps and checks the character before any file is written, and
// prints the mapping table; nullopt without --character.
std::optional<LoadedCharacter> load_character(const CharacterCli& cli);

// The motion re-solved on the character (metrics measured on it).
Motion on_character(const LoadedCharacter& character, const Motion& motion);

// Prints the re-solved motion's residuals on the character.
void report_character(const LoadedCharacter& character, const Motion& on, ResultOutput& out);

// The clip of poses of the character's proxy (already re-solved), written
// on the character's own skeleton, with its skinned mesh in FBX and glb, in
// the format and units of the preset. The character's hierarchy is written
// as it is: the preset's ground-level root joint is not added.
Status write_character_clip(const std::filesystem::path& path, ExportFormat format,
                            const ExportPreset& preset, const LoadedCharacter& character,
                            std::span<const Pose> poses, double fps);

}  // namespace reachdb::cli
