#pragma once
// The motions the interop tests write as BVH and check in Blender and Assimp,
// with our forward kinematics as the reference.
#include <string>
#include <vector>

#include "core/pose.hpp"
#include "core/skeleton.hpp"
#include "exporters/bvh.hpp"

namespace reachdb::interop {

// What both importers must agree on: joints, and the palm point (the
// RightHand End Site), world space in metres, reachdb axes (Y up).
inline constexpr double kInteropToleranceM = 1e-3;

struct InteropMotion {
    std::string name;
    Skeleton skeleton;
    std::vector<Pose> poses;
    double fps = 30;
    BvhUnits units = BvhUnits::kCentimetres;
    std::vector<int> checked_frames;  // BVH frame indices, 0-based
};

// Rest T-pose; the demo reach; random poses within limits in metres; a
// body turning one and a half times (Euler channels past 180 degrees).
std::vector<InteropMotion> interop_motions();

}  // namespace reachdb::interop
