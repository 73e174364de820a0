#include "core/generate/clearance.hpp"

#include <algorithm>
#include <cassert>

namespace reachdb {

CapsulesWs capsules_ws(const BodyCapsules& body, const WorldPose& world) {
    CapsulesWs ws;
    ws.count = static_cast<int>(body.capsules.size());
    assert(ws.count <= kMaxCapsules);
    for (int i = 0; i < ws.count; ++i) {
        const Capsule& c = body.capsules[i];
        ws.a[i] = to_world(world, c.joint, c.a_ls);
        ws.b[i] = to_world(world, c.joint, c.b_ls);
        ws.centre[i] = 0.5 * (ws.a[i] + ws.b[i]);
        ws.bound_m[i] = 0.5 * (c.b_ls - c.a_ls).norm() + c.radius_m;
    }
    return ws;
}

namespace {
double pair_clearance_m(const BodyCapsules& body, const CapsulesWs& ws, int i, int k) {
    return segment_distance(ws.a[i], ws.b[i], ws.a[k], ws.b[k]) - body.capsules[i].radius_m -
           body.capsules[k].radius_m;
}

// Bounding spheres: no point of the pair is nearer than this.
double pair_lower_bound_m(const CapsulesWs& ws, int i, int k) {
    return (ws.centre[i] - ws.centre[k]).norm() - ws.bound_m[i] - ws.bound_m[k];
}

// The sphere bound and the segment distance are rounded separately, so where
// they meet (touching bounding spheres) the bound may exceed the distance by
// a few ulp; a pair is skipped only when its bound is above the best by more.
constexpr double kBoundRoundingM = 1e-12;
}  // namespace

Clearance fast_min_clearance(const BodyCapsules& body, const CapsulesWs& ws) {
    Clearance best{INFINITY, -1, -1};
    for (const auto& [i, k] : body.checked_pairs) {
        if (pair_lower_bound_m(ws, i, k) >= best.distance_m) continue;
        const double d = pair_clearance_m(body, ws, i, k);
        if (d < best.distance_m) best = {d, i, k};
    }
    return best;
}

Clearance fast_min_clearance(const BodyCapsules& body, const CapsulesWs& ws,
                             const Clearance& hint) {
    Clearance best{INFINITY, -1, -1};
    if (hint.capsule_a >= 0 && hint.capsule_b >= 0)
        best = {pair_clearance_m(body, ws, hint.capsule_a, hint.capsule_b), hint.capsule_a,
                hint.capsule_b};
    for (const auto& [i, k] : body.checked_pairs) {
        // The sphere test without its square root: centres farther apart than
        // the best distance plus both bounds.
        const double reach = best.distance_m + kBoundRoundingM + ws.bound_m[i] + ws.bound_m[k];
        if (reach >= 0 && (ws.centre[i] - ws.centre[k]).squaredNorm() > reach * reach) continue;
        const double d = pair_clearance_m(body, ws, i, k);
        if (d < best.distance_m) best = {d, i, k};
    }
    return best;
}

}  // namespace reachdb
