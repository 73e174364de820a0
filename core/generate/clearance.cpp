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

Clearance fast_min_clearance(const BodyCapsules& body, const CapsulesWs& ws) {
    Clearance best{INFINITY, -1, -1};
    for (const auto& [i, k] : body.checked_pairs) {
        // Bounding spheres: no point of the pair is nearer than this.
        const double lower = (ws.centre[i] - ws.centre[k]).norm() - ws.bound_m[i] - ws.bound_m[k];
        if (lower >= best.distance_m) continue;
        const double d = segment_distance(ws.a[i], ws.b[i], ws.a[k], ws.b[k]) -
                         body.capsules[i].radius_m - body.capsules[k].radius_m;
        if (d < best.distance_m) best = {d, i, k};
    }
    return best;
}

}  // namespace reachdb
