#include "core/demo_motion.hpp"

#include <cassert>
#include <cmath>

#include "core/postures.hpp"

namespace reachdb {

namespace {
constexpr int X = 0, Y = 1;
// Reach pose angles (degrees) in the orders of core/joint_limits.cpp: the
// arm swings 70 forward (+Y), horizontal in the chest frame, the clavicle
// protracts 15 (85 in all: the hand ends in front of the right shoulder), the
// elbow bends 15, the trunk leans 3 per spine joint (so the arm points 9
// below horizontal in the world).
constexpr double kArmForwardDeg = 70.0;
constexpr double kClavicleProtractionDeg = 15.0;
constexpr double kElbowBendDeg = 15.0;
constexpr double kSpineLeanDeg = 3.0;

double smoothstep(double t) { return t * t * (3.0 - 2.0 * t); }
}  // namespace

Pose demo_reach_pose(const Skeleton& skeleton) {
    Pose pose = standing_pose(skeleton);
    pose.local[kRightShoulder] = axis_rotation(Y, deg_to_rad(kClavicleProtractionDeg));
    pose.local[kRightArm] = axis_rotation(Y, deg_to_rad(kArmForwardDeg));
    pose.local[kRightForeArm] = axis_rotation(Y, deg_to_rad(kElbowBendDeg));
    for (int j : {kSpine, kSpine1, kSpine2})
        pose.local[j] = axis_rotation(X, deg_to_rad(kSpineLeanDeg));
    return pose;
}

std::vector<Pose> demo_motion(const Skeleton& skeleton, double fps) {
    assert(fps > 0);
    const Pose start = standing_pose(skeleton);
    const Pose reach = demo_reach_pose(skeleton);
    const int last = std::max(2, static_cast<int>(std::lround(kDemoMotionDurationS * fps)));
    std::vector<Pose> frames;
    frames.reserve(static_cast<size_t>(last) + 1);
    for (int f = 0; f <= last; ++f) {
        // Out over the first half, back over the second.
        const double phase = 2.0 * f / last;
        const double w = smoothstep(phase <= 1.0 ? phase : 2.0 - phase);
        Pose pose = start;
        pose.root_ws = start.root_ws + w * (reach.root_ws - start.root_ws);
        for (int j = 0; j < kJointCount; ++j)
            pose.local[j] = canonical(start.local[j].slerp(w, reach.local[j]));
        frames.push_back(pose);
    }
    return frames;
}

}  // namespace reachdb
