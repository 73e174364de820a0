#pragma once
// A short hand-made test motion for exporters and viewers: from the standing
// pose the right arm reaches forward at shoulder height and returns. Not a
// natural reach (those come from the generator): a fixed clip to look at.
#include <vector>

#include "core/pose.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

inline constexpr double kDemoMotionDurationS = 1.5;

// The forward-reach pose at the middle of the demo motion, within joint limits.
Pose demo_reach_pose(const Skeleton& skeleton);

// Frames at fps (> 0) over kDemoMotionDurationS, first and last the standing
// pose: each joint slerps out to demo_reach_pose and back with smoothstep easing.
std::vector<Pose> demo_motion(const Skeleton& skeleton, double fps);

}  // namespace reachdb
