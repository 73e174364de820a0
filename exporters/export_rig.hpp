#pragma once
// The joint hierarchy that FBX, glb and BVH files carry, for any skeleton
// (reachdb's humanoid: exporters/humanoid_rig.hpp; an imported BVH:
// bvh_rig_clip in exporters/bvh.hpp; a user's character), each frame's local
// transforms, and a clip of them with an optional skinned mesh.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "core/result.hpp"
#include "exporters/skinned_mesh.hpp"

namespace reachdb {

// Bounds of what the writers accept (glTF skins index joints with 16 bits).
inline constexpr int kRigMaxJoints = 10000;

struct ExportRig {
    std::vector<std::string> names;  // #joints, unique, printable, not empty
    std::vector<int> parents;        // #joints, -1 for a top joint, parent < child
    std::vector<Vec3>
        rest_offset_m;  // #joints, rest translation in the parent's frame (top: world)
    std::vector<Quat> rest_rotation;  // #joints, rest rotation relative to the parent's frame
    // #joints or empty: the tip of a leaf in its joint's frame, metres (BVH
    // End Site; FBX and glb do not write it).
    std::vector<std::optional<Vec3>> end_site_m;

    int joint_count() const { return static_cast<int>(names.size()); }
    // Sizes, names, parents before children, finite unit rest transforms.
    Status validate() const;
};

// Local transforms of every rig joint at one frame (parent frame, metres).
struct RigFrame {
    std::vector<Vec3> translation_m;  // #joints
    std::vector<Quat> rotation;       // #joints, unit
};

// One clip on a rig: what the FBX, glb and BVH writers take.
struct RigClip {
    ExportRig rig;
    std::vector<RigFrame> frames;     // frame i at time i / fps, seconds
    double fps = 30;                  // (0, kMaxFps] (core/motion.hpp)
    std::optional<SkinnedMesh> mesh;  // written by FBX and glb when their options ask for it

    // The rig, the mesh, at least one frame, the rate, every frame's sizes,
    // finite translations and unit rotations (errors name the frame and joint).
    Status validate() const;
};

// Whether joint r's translation is written as animation: a top joint always,
// any other when some frame moves it off its rest offset (BVH position
// channels, a retargeted character's stretch).
bool translation_animated(const RigClip& clip, int r);

// The clip with a ground-level joint named kRootJointName above its top
// joints (for root-motion workflows) that follows the first top joint's
// horizontal position (x, z) without turning; the top joints keep their
// world transforms. Its frame is turned +90 degrees about X (its +Y points
// forward, +Z), as a root bone made in Blender is: importers that aim a bone
// along its local +Y (Blender's FBX importer) would otherwise aim it at the
// hips, connect the two bones and so drop the hips' height animation. The
// mesh's joint indices and bind pose follow. Fails when a joint already has
// the name.
Result<RigClip> with_root_joint(RigClip clip);

inline constexpr const char* kRootJointName = "root";

// Joint r's frame turned by `turn` (its world orientation becomes world *
// turn) with its children, End Site and bind pose expressed in the turned
// frame: every joint's world position and the skinned mesh stay the same.
void turn_joint_frame(RigClip& clip, int r, const Quat& turn);

// World positions of every rig joint (metres), composed from a RigFrame.
std::vector<Vec3> rig_world_positions(const ExportRig& rig, const RigFrame& frame);

// The rest world transform of every rig joint (metres): the default bind pose.
std::vector<Eigen::Isometry3d> rig_rest_world(const ExportRig& rig);

// The bind pose a clip's mesh is skinned in: its own, else the rig's rest.
std::vector<Eigen::Isometry3d> mesh_bind_world(const RigClip& clip);

// #in frames at fps_in -> frames at fps_out covering the same span (as
// core/resample.hpp does for poses): translations lerped, rotations slerped.
std::vector<RigFrame> resample_rig_frames(std::span<const RigFrame> in, double fps_in,
                                          double fps_out);

}  // namespace reachdb
