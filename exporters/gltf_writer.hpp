#pragma once
// The humanoid and one clip as binary glTF 2.0 (.glb): an "Armature" node
// holding the joint nodes in the T-pose, a skin over them (so importers
// build an armature), optionally the capsule body skinned to the joints, and
// one animation with a rotation channel on every joint and translation on
// the top joint(s), a key at every frame (LINEAR).
// Written by hand from the glTF 2.0 specification (Khronos, section 4.4 GLB).
#include <filesystem>
#include <span>
#include <string>

#include "core/pose.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

struct GltfOptions {
    std::string clip_name = "reach";  // the animation's name
    bool with_root_joint = false;     // "root" on the ground, parent of Hips, carrying x and z
    bool with_mesh = false;  // the capsule body (exporters/body_mesh.hpp) as a skinned mesh

    Status validate() const;
};

// The file's bytes; glTF lengths are metres, times seconds from frame 0.
Result<std::string> encode_glb(const Skeleton& skeleton, std::span<const Pose> frames, double fps,
                               const GltfOptions& options = {});

// encode_glb, written atomically.
Status write_glb(const std::filesystem::path& path, const Skeleton& skeleton,
                 std::span<const Pose> frames, double fps, const GltfOptions& options = {});

}  // namespace reachdb
