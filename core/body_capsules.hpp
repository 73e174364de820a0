#pragma once
// The body volume as capsules, one per segment, and the self-collision
// clearance between segments that are not neighbours.
#include <array>
#include <span>
#include <utility>
#include <vector>

#include "core/forward_kinematics.hpp"

namespace reachdb {

struct Capsule {
    int joint;        // the frame the capsule moves with
    Vec3 a_ls, b_ls;  // axis end points, joint frame, metres
    double radius_m;
};

struct BodyCapsules {
    std::vector<Capsule> capsules;
    // Pairs of capsule indices whose clearance is checked: not neighbours in
    // the tree (joints two or fewer links apart) and not both in the torso.
    std::vector<std::array<int, 2>> checked_pairs;
};

// Radii scale with body height (docs/skeleton.md).
BodyCapsules make_body_capsules(const Skeleton& skeleton);

struct Clearance {
    double distance_m = 0;  // surface distance; negative when they overlap
    int capsule_a = -1, capsule_b = -1;
};

// The smallest clearance over the checked pairs.
Clearance min_clearance(const BodyCapsules& body, const WorldPose& world);

// The smallest clearance over checked pairs that involve one of the given
// joints' capsules (e.g. only the moving arm), cheaper for planning.
Clearance min_clearance_involving(const BodyCapsules& body, const WorldPose& world,
                                  std::span<const int> joints);

// Closest points of segments p0-p1 and q0-q1 (Ericson, Real-Time Collision
// Detection, 5.1.9), and their distance.
std::pair<Vec3, Vec3> segment_closest_points(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                             const Vec3& q1);
double segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

}  // namespace reachdb
