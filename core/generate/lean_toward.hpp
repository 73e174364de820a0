#pragma once
// The trunk turns and bends only toward the goal (Kaminski, Bock & Gentile
// 1995; shared reference "Trunk recruitment"). The generator solves its goal
// posture under these bounds, and the synthesis post-processing its end
// correction, so neither leans a reach away from its target.
#include "core/generate/reach_body.hpp"

namespace reachdb {

// The body with, per reach, the pelvis rotation and spine angles that would
// lean or turn the trunk away from goal_ws bounded at standing, the pelvis
// shifting only toward the goal's side and barely forward (balance then
// comes from the hips moving back), and the shoulder girdle elevating at
// most max_shrug_rad. A sideways bend (roll) is allowed for lateral goals
// only, and only with allow_roll: rolled after a turn, the trunk can tip backward.
ReachBody lean_toward(const ReachBody& body, const Vec3& goal_ws, bool allow_roll,
                      double max_shrug_rad);

// Whether the chest of a posture leans more than a few degrees, horizontally
// away from the goal (more than 90 deg from the goal's direction from the hips).
bool leans_away(const ReachBody& body, const ActiveConfig& q, const Vec3& goal_ws);

// The bounds a goal posture is tried in, in order: leaning only toward the
// goal with a sideways bend (level 0), without it (1: a bend after a turn
// tips the trunk back), then the whole range (2: goals against the body).
inline constexpr int kLeanLevels = 3;
ReachBody lean_level(const ReachBody& body, const Vec3& goal_ws, int level, double max_shrug_rad);

// Whether a posture solved at `level` ends the search: it converged, and
// does not lean away from the goal unless solved in the whole range.
bool ends_lean_search(const ReachBody& level_body, int level, bool converged, const ActiveConfig& q,
                      const Vec3& goal_ws);

}  // namespace reachdb
