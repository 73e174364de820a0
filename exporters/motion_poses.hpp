#pragma once
// A Motion's dense frames as poses, the input of the clip writers
// (write_fbx, write_glb, humanoid_clip).
#include <vector>

#include "core/motion.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

// Fails on an empty motion or a frame that does not unpack (the error names the frame).
Result<std::vector<Pose>> motion_poses(const Motion& motion);

// The reaching palm's centre (the end site of motion.hand's hand) per dense
// frame, or per keyframe for a motion without frames; world space, metres.
// For the previews' palm paths (preview_png, viewer_html).
Result<std::vector<Vec3>> palm_path_ws(const Skeleton& skeleton, const Motion& motion);

}  // namespace reachdb
