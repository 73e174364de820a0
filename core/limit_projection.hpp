#pragma once
// Poses moved into the joint ranges of core/joint_limits.hpp: each local
// rotation outside its range is replaced by the one with each Euler angle of
// its joint's order clamped (clamp_to_limits). The clamp is continuous in the
// rotation away from gimbal lock, so a smooth motion stays smooth; rotations
// already inside are left bit for bit as they are.
#include <vector>

#include "core/pose.hpp"

namespace reachdb {

// Clamps the joints of `pose` that lie outside their range; returns whether any did.
bool project_to_limits(Pose& pose);

// The same for pose vectors: frames[first] .. frames[last - 1] (last < 0: to the end).
// Fails on a bad pose vector.
Status project_frames_to_limits(std::vector<PoseVector>& frames, std::size_t first = 0,
                                long last = -1);

}  // namespace reachdb
