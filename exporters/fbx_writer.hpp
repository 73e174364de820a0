#pragma once
// One clip on any rig (exporters/export_rig.hpp) as a binary FBX 7.4 file:
// LimbNode models with Skeleton node attributes in the rest pose, one
// AnimationStack with Euler rotation curves on every joint and translation
// curves on the top joint(s) and on every joint that moves off its rest
// offset, a key at every frame. Optionally the clip's skinned mesh, so that
// an engine (Unreal) can create its Skeleton asset from the first file, and
// a ground-level "root" joint carrying the horizontal motion. The humanoid
// overloads write reachdb's humanoid (exporters/humanoid_rig.hpp) this way.
#include <filesystem>
#include <span>
#include <string>

#include "core/pose.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"
#include "exporters/export_rig.hpp"

namespace reachdb {

enum class FbxUnits {
    kCentimetres,  // UnitScaleFactor 1 (the FBX and Unreal default)
    kMetres,       // UnitScaleFactor 100
};

struct FbxOptions {
    FbxUnits units = FbxUnits::kCentimetres;
    std::string clip_name = "reach";  // AnimationStack and Take name
    bool with_mesh = false;        // the clip's skinned mesh (the humanoid's: the capsule body) and
                                   // its BindPose
    bool with_root_joint = false;  // "root" on the ground above the top joint, carrying x and z
                                   // (exporters/export_rig.hpp with_root_joint)

    Status validate() const;
};

// The file's bytes: frame 0 at time 0, the time span exactly (frames - 1) /
// fps. The clip and options are validated first.
Result<std::string> encode_fbx(const RigClip& clip, const FbxOptions& options = {});

// encode_fbx, written atomically.
Status write_fbx(const std::filesystem::path& path, const RigClip& clip,
                 const FbxOptions& options = {});

// The humanoid: humanoid_rig_clip of the poses, then as above.
Result<std::string> encode_fbx(const Skeleton& skeleton, std::span<const Pose> frames, double fps,
                               const FbxOptions& options = {});

Status write_fbx(const std::filesystem::path& path, const Skeleton& skeleton,
                 std::span<const Pose> frames, double fps, const FbxOptions& options = {});

// FBX time units per second (FBX SDK FbxTime; fbx_utils.py FBX_KTIME).
inline constexpr std::int64_t kFbxTicksPerSecond = 46186158000;

// The FBX time of frame i at fps, rounded to the nearest tick.
std::int64_t fbx_frame_time(std::int64_t frame, double fps);

}  // namespace reachdb
