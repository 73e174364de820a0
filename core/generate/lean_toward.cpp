#include "core/generate/lean_toward.hpp"

#include <algorithm>
#include <cmath>

namespace reachdb {

ReachBody lean_toward(const ReachBody& body, const Vec3& goal_ws, bool allow_roll,
                      double max_shrug_rad) {
    ReachBody b = body;
    // The shoulder girdle elevates (its second angle, negative up) no further
    // than a person would shrug.
    b.lower[kDofClavicle + 1] = std::max(b.lower[kDofClavicle + 1], -max_shrug_rad);
    const Vec3 hips = body.standing_world.position_ws[kHips];
    const double h = body.skeleton.height_m;
    constexpr double kMidlineH = 0.03;     // goals this near the midline may take either side
    constexpr double kLateralH = 0.10;     // goals this far to a side may bend the trunk sideways
    constexpr double kMaxForwardH = 0.01;  // pelvis travel forward
    const double side = goal_ws.x() - hips.x();  // + toward the left (+X)
    auto at_least_standing = [&](int dof) { b.lower[dof] = std::max(b.lower[dof], 0.0); };
    auto at_most_standing = [&](int dof) { b.upper[dof] = std::min(b.upper[dof], 0.0); };
    b.upper[kDofRoot + 2] = std::min(b.upper[kDofRoot + 2], kMaxForwardH * h);
    // Pitch (+ forward): Hips' second angle, the spine's first.
    if (goal_ws.z() > hips.z()) {
        at_least_standing(kDofHips + 1);
        at_least_standing(kDofSpine + 0);
    }
    // Yaw (+ turns the front toward +X): Hips' first angle, the spine's third.
    // Roll (+ bends toward -X): Hips' third angle, the spine's second.
    const double front = goal_ws.z() - hips.z();
    const bool roll = allow_roll && std::abs(side) > std::max(kLateralH * h, std::abs(front));
    if (side < -kMidlineH * h) {
        at_most_standing(kDofRoot + 0);
        at_most_standing(kDofHips + 0);
        at_most_standing(kDofSpine + 2);
        at_least_standing(kDofHips + 2);
        at_least_standing(kDofSpine + 1);
    } else if (side > kMidlineH * h) {
        at_least_standing(kDofRoot + 0);
        at_least_standing(kDofHips + 0);
        at_least_standing(kDofSpine + 2);
        at_most_standing(kDofHips + 2);
        at_most_standing(kDofSpine + 1);
    }
    if (!roll) {
        for (int dof : {kDofHips + 2, kDofSpine + 1}) {
            at_least_standing(dof);
            at_most_standing(dof);
        }
    }
    return b;
}

bool leans_away(const ReachBody& body, const ActiveConfig& q, const Vec3& goal_ws) {
    constexpr double kLeanRad = deg_to_rad(5);  // less is standing, not leaning
    const Vec3 up0 = body.standing_world.rotation_ws[kSpine2] * Vec3::UnitY();
    const Vec3 up = pose_body(body, q).world.rotation_ws[kSpine2] * Vec3::UnitY();
    if (up.dot(up0) > std::cos(kLeanRad)) return false;
    const Vec3 to_goal = goal_ws - body.standing_world.position_ws[kHips];
    const Vec3 lean = up - up0;
    return lean.x() * to_goal.x() + lean.z() * to_goal.z() < 0;
}

ReachBody lean_level(const ReachBody& body, const Vec3& goal_ws, int level, double max_shrug_rad) {
    return level + 1 < kLeanLevels ? lean_toward(body, goal_ws, level == 0, max_shrug_rad) : body;
}

bool ends_lean_search(const ReachBody& level_body, int level, bool converged, const ActiveConfig& q,
                      const Vec3& goal_ws) {
    return converged && (level + 1 == kLeanLevels || !leans_away(level_body, q, goal_ws));
}

}  // namespace reachdb
