#pragma once
// A Motion's dense frames as poses, the input of the clip writers
// (write_fbx, write_glb, humanoid_clip).
#include <vector>

#include "core/motion.hpp"
#include "core/result.hpp"

namespace reachdb {

// Fails on an empty motion or a frame that does not unpack (the error names the frame).
Result<std::vector<Pose>> motion_poses(const Motion& motion);

}  // namespace reachdb
