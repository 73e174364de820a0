#pragma once
// The R*Tree query function reachdb_goal_sphere(x, y, z, r) over motion_goals:
//   SELECT ... FROM motion_goals g WHERE g.id MATCH reachdb_goal_sphere(x, y, z, r)
// keeps the goals whose (float32, rounded outwards) box comes within r metres
// of the point, pruning whole R*Tree nodes on the way, and visits them
// nearest first: the score is the squared distance from the point to the
// box, and SQLite's R*Tree walks its queue in increasing score
// (https://www.sqlite.org/rtree.html, "Custom R-Tree Queries"). So a radius
// query reads only the tree nodes the sphere touches, and a k-nearest query
// can stop once the next box lies farther than the k-th goal found. The box
// contains the exact goal, so the exact distance is never below the score;
// callers test the exact goal columns. r = infinity keeps every goal.
#include <string_view>

#include "core/math.hpp"
#include "core/result.hpp"
#include "db/sqlite.hpp"

namespace reachdb::db {

inline constexpr std::string_view kGoalSphereFunction = "reachdb_goal_sphere";

// Register the function on a connection (done by Library::open).
Status register_goal_sphere(Connection& conn);

// Squared distance from p to the box [min_x, max_x] x [min_y, max_y] x
// [min_z, max_z] (R*Tree column order), 0 inside: the score of an entry.
double box_distance2(const double box[6], const Vec3& p);

}  // namespace reachdb::db
