#pragma once
// The humanoid and one clip as a binary FBX 7.4 file: LimbNode models with
// Skeleton node attributes in the T-pose, one AnimationStack with Euler
// rotation curves on every joint and translation curves on the top joint(s),
// a key at every frame. Optionally a capsule body skinned to the joints, so
// that an engine (Unreal) can create its Skeleton asset from the first file,
// and a ground-level "root" joint carrying the horizontal motion.
#include <filesystem>
#include <span>
#include <string>

#include "core/pose.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

enum class FbxUnits {
    kCentimetres,  // UnitScaleFactor 1 (the FBX and Unreal default)
    kMetres,       // UnitScaleFactor 100
};

struct FbxOptions {
    FbxUnits units = FbxUnits::kCentimetres;
    std::string clip_name = "reach";  // AnimationStack and Take name
    bool with_mesh = false;           // capsule body skinned to the joints, plus a BindPose
    bool with_root_joint = false;     // "root" on the ground, parent of Hips, carrying x and z

    Status validate() const;
};

// The file's bytes: frames are the clip at fps, frame 0 at time 0; the time
// span is exactly (frames - 1) / fps.
Result<std::string> encode_fbx(const Skeleton& skeleton, std::span<const Pose> frames, double fps,
                               const FbxOptions& options = {});

// encode_fbx, written atomically.
Status write_fbx(const std::filesystem::path& path, const Skeleton& skeleton,
                 std::span<const Pose> frames, double fps, const FbxOptions& options = {});

// FBX time units per second (FBX SDK FbxTime; fbx_utils.py FBX_KTIME).
inline constexpr std::int64_t kFbxTicksPerSecond = 46186158000;

// The FBX time of frame i at fps, rounded to the nearest tick.
std::int64_t fbx_frame_time(std::int64_t frame, double fps);

}  // namespace reachdb
