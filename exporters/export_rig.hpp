#pragma once
// The joint hierarchy that FBX and glTF files carry: the 22 humanoid joints,
// optionally below a ground-level "root" joint that takes the horizontal
// motion (for root-motion workflows), and each frame's local transforms.
// The root joint's frame is turned +90 degrees about X (its +Y points
// forward, +Z), as a root bone made in Blender is: importers that aim a bone
// along its local +Y (Blender's FBX importer) would otherwise aim it at the
// hips, connect the two bones and so drop the hips' height animation.
#include <span>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "core/motion.hpp"
#include "core/pose.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

struct ExportRig {
    std::vector<std::string> names;   // #joints, unique
    std::vector<int> parents;         // #joints, -1 for the top joint, parent < child
    std::vector<Vec3> rest_offset_m;  // #joints, T-pose offset in the parent's frame (top: world)
    std::vector<Quat> rest_rotation;  // #joints, T-pose rotation relative to the parent's frame
    std::vector<int> humanoid_joint;  // #joints, the core Joint index, -1 for "root"
    bool has_root_joint = false;

    int joint_count() const { return static_cast<int>(names.size()); }
    // Rig index of a core Joint.
    int index_of(int humanoid) const { return humanoid + (has_root_joint ? 1 : 0); }
};

inline constexpr const char* kRootJointName = "root";

ExportRig make_export_rig(const Skeleton& skeleton, bool with_root_joint);

// Local transforms of every rig joint at one frame (parent frame, metres).
struct RigFrame {
    std::vector<Vec3> translation_m;
    std::vector<Quat> rotation;
};

RigFrame rig_frame(const ExportRig& rig, const Skeleton& skeleton, const Pose& pose);

// World positions of every rig joint (metres), composed from a RigFrame.
std::vector<Vec3> rig_world_positions(const ExportRig& rig, const RigFrame& frame);

// The T-pose world transform of every rig joint (metres): the bind pose.
std::vector<Eigen::Isometry3d> rig_rest_world(const ExportRig& rig);

// Rotation of the root joint's frame relative to world space.
Quat root_joint_rotation();

// Checks shared by the writers: at least one frame, a frame rate in
// (0, kMaxFps] (core/motion.hpp), finite poses with unit quaternions (errors
// name the frame and joint).
Status validate_clip(std::span<const Pose> frames, double fps);

}  // namespace reachdb
