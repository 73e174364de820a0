#pragma once
// One clip on any rig (exporters/export_rig.hpp) as binary glTF 2.0 (.glb):
// an "Armature" node holding the joint nodes in the rest pose, a skin over
// them (so importers build an armature), optionally the clip's skinned mesh,
// and one animation with a rotation channel on every joint and translation
// on the top joint(s) and every joint that moves off its rest offset, a key
// at every frame (LINEAR). The humanoid overloads write reachdb's humanoid
// (exporters/humanoid_rig.hpp) this way.
// Written by hand from the glTF 2.0 specification (Khronos, section 4.4 GLB).
#include <filesystem>
#include <span>
#include <string>

#include "core/pose.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"
#include "exporters/export_rig.hpp"

namespace reachdb {

struct GltfOptions {
    std::string clip_name = "reach";  // the animation's name
    bool with_root_joint = false;     // "root" on the ground above the top joint, carrying x and z
                                      // (exporters/export_rig.hpp with_root_joint)
    bool with_mesh = false;           // the clip's skinned mesh (the humanoid's: the capsule body)

    Status validate() const;
};

// The file's bytes; glTF lengths are metres, times seconds from frame 0.
// The clip and options are validated first.
Result<std::string> encode_glb(const RigClip& clip, const GltfOptions& options = {});

// encode_glb, written atomically.
Status write_glb(const std::filesystem::path& path, const RigClip& clip,
                 const GltfOptions& options = {});

// The humanoid: humanoid_rig_clip of the poses, then as above.
Result<std::string> encode_glb(const Skeleton& skeleton, std::span<const Pose> frames, double fps,
                               const GltfOptions& options = {});

Status write_glb(const std::filesystem::path& path, const Skeleton& skeleton,
                 std::span<const Pose> frames, double fps, const GltfOptions& options = {});

}  // namespace reachdb
