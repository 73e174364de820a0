#pragma once
// Poses of a clip at another frame rate over the same span, or stretched to
// a given frame count (time-normalised blend spaces).
#include <cstddef>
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

// #in poses -> count poses, the first and last at the first and last of in
// and the rest evenly between (the clip's time scaled by (count - 1) /
// (#in - 1)), interpolated as above. Fewer than two poses return the input;
// count is at least 2.
std::vector<Pose> resample_to_count(std::span<const Pose> in, std::size_t count);

// Where each frame of resample_poses falls in its input: between in[k] and
// in[k + 1] at fraction a (0..1), for any per-frame data resampled the same
// way (exporters/export_rig.hpp). in_count is at least 2.
struct ResampleStep {
    std::size_t k;
    double a;
};
std::vector<ResampleStep> resample_steps(std::size_t in_count, double fps_in, double fps_out);

}  // namespace reachdb
