#pragma once
// Poses moved into the joint ranges of core/joint_limits.hpp: each local
// rotation outside its range is replaced by the in-range rotation nearest to
// it (geodesic angle), found on the Euler angles of its joint's order.
// Clamping each angle alone (clamp_to_limits) is not that near a gimbal lock:
// the hanging upper arm sits close to its shoulder's lock, where the first
// and last angles swing against each other from frame to frame and clamping
// them turns the arm by tens of degrees. Rotations already inside are left
// bit for bit as they are.
#include <span>
#include <vector>

#include "core/pose.hpp"

namespace reachdb {

// The rotation within `joint`'s range nearest to `local`: exact for joints
// whose free angles lead their order (clavicle, forearm, wrist, knee, toe:
// a closed form), else a local minimum of the descent from the clamped
// angles, never farther than those.
Quat nearest_in_range(int joint, const Quat& local);

// Projects the joints of `pose` that lie outside their range (only those in
// `joints` when it is not empty); returns whether any did.
bool project_to_limits(Pose& pose, std::span<const int> joints = {});

// The same for pose vectors: frames[first] .. frames[last - 1] (last < 0: to the end).
// Fails on a bad pose vector.
Status project_frames_to_limits(std::vector<PoseVector>& frames, std::size_t first = 0,
                                long last = -1, std::span<const int> joints = {});

}  // namespace reachdb
