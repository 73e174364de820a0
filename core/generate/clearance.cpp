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

std::pair<Vec3, Vec3> segment_closest_points(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                             const Vec3& q1) {
    const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
    const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
    constexpr double kDegenerate = 1e-18;  // squared length of a point-like segment
    double s = 0, t = 0;
    if (a <= kDegenerate && e <= kDegenerate) return {p0, q0};
    if (a <= kDegenerate) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = d1.dot(r);
        if (e <= kDegenerate) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = d1.dot(d2), denom = a * e - b * b;
            s = denom > kDegenerate ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0) {
                t = 0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1) {
                t = 1;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    return {p0 + d1 * s, q0 + d2 * t};
}

}  // namespace reachdb
