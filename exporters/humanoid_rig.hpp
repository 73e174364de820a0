#pragma once
// reachdb's 22-joint humanoid as a RigClip (exporters/export_rig.hpp), the
// form the FBX, glb and BVH writers take: the skeleton's T-pose offsets with
// identity rest rotations, End Sites on the leaves (RightHand's at the palm
// centre, the reach point), and the capsule body (exporters/body_mesh.hpp)
// as its skinned mesh, each vertex bound with weight 1 to its capsule's joint.
#include <span>

#include "core/pose.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"
#include "exporters/export_rig.hpp"
#include "exporters/skinned_mesh.hpp"

namespace reachdb {

ExportRig humanoid_rig(const Skeleton& skeleton);

// A pose as local transforms of humanoid_rig's joints: the Hips at the root
// position (world, metres), the others at their offsets.
RigFrame humanoid_rig_frame(const Skeleton& skeleton, const Pose& pose);

// The capsule body in the T-pose, named "Body", joints indexed as in humanoid_rig.
SkinnedMesh humanoid_body_mesh(const Skeleton& skeleton);

// The checks of a humanoid clip before it becomes a RigClip: at least one
// frame, a frame rate in (0, kMaxFps] (core/motion.hpp), finite poses with
// unit quaternions (errors name the frame and joint).
Status validate_clip(std::span<const Pose> frames, double fps);

// The poses as a clip on humanoid_rig, with humanoid_body_mesh when with_mesh.
Result<RigClip> humanoid_rig_clip(const Skeleton& skeleton, std::span<const Pose> frames,
                                  double fps, bool with_mesh);

}  // namespace reachdb
