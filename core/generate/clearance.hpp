#pragma once
// Self-collision clearance as core/body_capsules.hpp min_clearance measures
// it, made cheap for the generator's inner loops: capsule axes are put in
// world space once per pose, and pairs whose bounding spheres are already
// farther apart than the best distance so far are skipped.
#include <array>
#include <utility>

#include "core/body_capsules.hpp"

namespace reachdb {

inline constexpr int kMaxCapsules = 32;

struct CapsulesWs {
    int count = 0;
    std::array<Vec3, kMaxCapsules> a, b, centre;  // axis ends and midpoint, world space
    std::array<double, kMaxCapsules> bound_m;     // half axis length + radius
};

CapsulesWs capsules_ws(const BodyCapsules& body, const WorldPose& world);

// The smallest clearance over the checked pairs (the same value as min_clearance).
Clearance fast_min_clearance(const BodyCapsules& body, const CapsulesWs& ws);

// The same, measured first on the pair of `hint` (e.g. the previous frame's
// closest pair; ignored when its capsules are -1): a tight bound from the
// start lets the sphere test skip most pairs. The distance is the smallest
// of the computed pair distances, as without the hint (the pair reported on
// a tie may differ).
Clearance fast_min_clearance(const BodyCapsules& body, const CapsulesWs& ws, const Clearance& hint);

}  // namespace reachdb
