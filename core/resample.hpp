#pragma once
// Poses of a clip at another frame rate over the same span.
#include <span>
#include <vector>

#include "core/pose.hpp"

namespace reachdb {

// #in poses at fps_in -> poses at fps_out covering the same span (the last
// frame at the nearest whole frame of fps_out): roots lerped (world space,
// metres), joint rotations slerped and kept with w >= 0. Fewer than two
// poses or equal rates return the input. Rates are positive (checked by the
// callers' options).
std::vector<Pose> resample_poses(std::span<const Pose> in, double fps_in, double fps_out);

}  // namespace reachdb
