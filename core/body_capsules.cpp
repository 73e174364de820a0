#include "core/body_capsules.hpp"

#include <algorithm>
#include <cmath>

namespace reachdb {

namespace {
// Tree distance (links) between two joints.
int link_distance(int a, int b) {
    auto depth = [](int j) {
        int d = 0;
        for (; kJointParents[j] >= 0; j = kJointParents[j]) ++d;
        return d;
    };
    int da = depth(a), db = depth(b), links = 0;
    for (; da > db; --da, ++links) a = kJointParents[a];
    for (; db > da; --db, ++links) b = kJointParents[b];
    for (; a != b; links += 2) {
        a = kJointParents[a];
        b = kJointParents[b];
    }
    return links;
}

bool is_torso(int joint) { return joint <= kSpine2; }

// Neighbours share a joint region and always touch; they are not checked.
constexpr int kNeighbourLinks = 2;
}  // namespace

BodyCapsules make_body_capsules(const Skeleton& s) {
    const double h = s.height_m;
    const auto& o = s.offset_ls;
    BodyCapsules body;
    auto add = [&](int joint, Vec3 a, Vec3 b, double radius_h) {
        body.capsules.push_back({joint, a, b, radius_h * h});
    };
    // Torso as horizontal capsules across its width (a torso is wider than
    // deep); radii from chest depth about 0.12 H.
    add(kHips, Vec3(-0.055, -0.005, 0) * h, Vec3(0.055, -0.005, 0) * h, 0.060);
    add(kSpine, Vec3(-0.040, 0.030, 0) * h, Vec3(0.040, 0.030, 0) * h, 0.060);
    add(kSpine1, Vec3(-0.045, 0.035, 0) * h, Vec3(0.045, 0.035, 0) * h, 0.060);
    add(kSpine2, Vec3(-0.050, 0.050, 0) * h, Vec3(0.050, 0.050, 0) * h, 0.060);
    add(kNeck, Vec3::Zero(), o[kHead], 0.030);
    add(kHead, Vec3(0, 0.035, 0.010) * h, Vec3(0, 0.065, 0.010) * h, 0.055);
    for (int side = 0; side < 2; ++side) {
        const int arm = side ? kRightArm : kLeftArm;
        const int fore = side ? kRightForeArm : kLeftForeArm;
        const int hand = side ? kRightHand : kLeftHand;
        const int thigh = side ? kRightUpLeg : kLeftUpLeg;
        const int shank = side ? kRightLeg : kLeftLeg;
        const int foot = side ? kRightFoot : kLeftFoot;
        add(arm, Vec3::Zero(), o[fore], 0.027);
        add(fore, Vec3::Zero(), o[hand], 0.022);
        // Wrist to the finger middle, 0.8 hand lengths (0.108 H).
        add(hand, Vec3::Zero(), s.end_site_ls[hand] * (0.8 / kPalmFractionOfHand), 0.018);
        add(thigh, Vec3::Zero(), o[shank], 0.045);
        add(shank, Vec3::Zero(), o[foot], 0.032);
        add(foot, Vec3(0, -0.018, -0.020) * h, Vec3(0, -0.018, 0.095) * h, 0.020);
    }
    const int n = static_cast<int>(body.capsules.size());
    for (int i = 0; i < n; ++i)
        for (int k = i + 1; k < n; ++k) {
            const int a = body.capsules[i].joint, b = body.capsules[k].joint;
            if (link_distance(a, b) > kNeighbourLinks && !(is_torso(a) && is_torso(b)))
                body.checked_pairs.push_back({i, k});
        }
    return body;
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

double segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
    const auto [p, q] = segment_closest_points(p0, p1, q0, q1);
    return (p - q).norm();
}

namespace {
double pair_clearance(const BodyCapsules& body, const WorldPose& w, int i, int k) {
    const Capsule& a = body.capsules[i];
    const Capsule& b = body.capsules[k];
    return segment_distance(to_world(w, a.joint, a.a_ls), to_world(w, a.joint, a.b_ls),
                            to_world(w, b.joint, b.a_ls), to_world(w, b.joint, b.b_ls)) -
           a.radius_m - b.radius_m;
}
}  // namespace

Clearance min_clearance(const BodyCapsules& body, const WorldPose& world) {
    Clearance best{INFINITY, -1, -1};
    for (const auto& [i, k] : body.checked_pairs)
        if (const double d = pair_clearance(body, world, i, k); d < best.distance_m)
            best = {d, i, k};
    return best;
}

Clearance min_clearance_involving(const BodyCapsules& body, const WorldPose& world,
                                  std::span<const int> joints) {
    auto moving = [&](int capsule) {
        return std::find(joints.begin(), joints.end(), body.capsules[capsule].joint) !=
               joints.end();
    };
    Clearance best{INFINITY, -1, -1};
    for (const auto& [i, k] : body.checked_pairs)
        if (moving(i) || moving(k))
            if (const double d = pair_clearance(body, world, i, k); d < best.distance_m)
                best = {d, i, k};
    return best;
}

}  // namespace reachdb
