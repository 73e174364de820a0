#pragma once
// manifest.json of an export folder (docs/export.md, "Manifest"; schema:
// schemas/export-manifest.schema.json). Lengths in metres, angles in
// radians whatever the clips' units; NaN and nullopt are written as null.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "core/motion.hpp"

namespace reachdb {

inline constexpr const char* kManifestName = "manifest.json";
// 2: blend_space holds one or more blend spaces (issue 20); clips' import_settings.
// 3: clips' skeleton (issue 18: imported clips of any skeleton in FBX and glb).
inline constexpr int kManifestVersion = 3;

// The frame every writer writes: Y up, the character facing +Z, its left on +X.
nlohmann::ordered_json world_axes_json();

struct ManifestModel {
    int64_t id = 0;
    std::string name;  // empty when the library no longer has it
};

// The skeleton a clip is written on.
struct ManifestSkeleton {
    int joint_count = 0;      // joints in the file, a preset's root joint included
    std::string joint_names;  // kHumanoidJointNames, kFileJointNames (the imported file's own)
                              // or kCharacterJointNames
};
inline constexpr const char* kHumanoidJointNames = "reachdb-humanoid";
inline constexpr const char* kFileJointNames = "imported-file";
// The user's character's bones (--character; the manifest's "character" maps them).
inline constexpr const char* kCharacterJointNames = "character";

struct ManifestClip {
    std::string file;
    int64_t motion_id = 0;
    std::string source;  // "ground-truth", "network", "imported"
    std::optional<ManifestModel> model;
    std::optional<int64_t> sweep_id, seed;
    double height_m = NAN, velocity_mps = NAN;
    Vec3 goal_ws = Vec3::Constant(NAN);        // palm centre at the end, start frame
    Quat goal_rot = Quat(NAN, NAN, NAN, NAN);  // RightHand world rotation at the end
    double duration_s = NAN;
    double fps = 0;  // as written
    int64_t frame_count = 0;
    std::string units;          // "cm" or "m"
    bool axes_unknown = false;  // written in the imported file's own axes: null
    ManifestSkeleton skeleton;
    MotionMetrics metrics;
    std::vector<double> blend_coordinates;  // with a blend space only
    std::string blend_space;                // its name, with a blend space only
    std::string import_settings;            // the Godot sidecar's file name, or empty: null
};

struct ManifestSkipped {
    int64_t motion_id = 0;
    std::string source, reason;
};

struct ManifestSweep {
    int64_t id = 0;
    std::string name, description, config_json;  // config as stored (JSON, else kept as text)
};

// The user's character the clips are on (--character, docs/retarget.md).
struct ManifestCharacter {
    std::string file, sha256;  // as given; hex SHA-256 of its bytes
    std::string mapping_file;  // --mapping, empty: null
    std::string convention;    // the naming convention the bones matched
    std::string reach_point;   // "palm" or "hand-end"
    double height_m = NAN;     // the body height the reach was solved for
    // Every reachdb joint and the bone that plays it, "" for none (null).
    std::vector<std::pair<std::string, std::string>> joints;
};
nlohmann::ordered_json character_json(const ManifestCharacter& character);

struct ExportManifest {
    std::string created_at, library, clip_format;
    std::string preset, preset_note;  // empty: null
    std::string units;
    std::optional<double> fps;  // the resampling rate; nullopt: each motion's own
    std::vector<ManifestClip> clips;
    std::vector<ManifestSkipped> skipped;
    std::vector<ManifestSweep> sweeps;
    nlohmann::ordered_json blend_space;  // null without --blend-space (cli/blend_space_json.hpp)
    std::optional<ManifestCharacter> character;  // written only with --character
};

nlohmann::ordered_json manifest_json(const ExportManifest& manifest);

}  // namespace reachdb
