#include "db/goal_sphere.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/text.hpp"

namespace reachdb::db {

namespace {

// Boxes whose nearest point is within this relative slack of r are kept:
// the squared distances are rounded doubles, and a goal exactly on the
// sphere must not be lost to the last bit (the exact test follows in SQL).
constexpr double kRadiusSlack = 1e-12;

double far_distance2(const double box[6], const Vec3& p) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
        const double d = std::max(std::abs(p[a] - box[2 * a]), std::abs(p[a] - box[2 * a + 1]));
        d2 += d * d;
    }
    return d2;
}

int goal_sphere(sqlite3_rtree_query_info* q) {
    if (q->nParam != 4 || q->nCoord != 6) return SQLITE_ERROR;
    const Vec3 p(q->aParam[0], q->aParam[1], q->aParam[2]);
    const double r = q->aParam[3];
    const double r2 = r * r * (1 + kRadiusSlack);
    const double near2 = box_distance2(q->aCoord, p);
    q->rScore = near2;
    if (q->eParentWithin == FULLY_WITHIN)
        q->eWithin = FULLY_WITHIN;
    else if (near2 > r2)
        q->eWithin = NOT_WITHIN;
    else
        q->eWithin = far_distance2(q->aCoord, p) <= r2 ? FULLY_WITHIN : PARTLY_WITHIN;
    return SQLITE_OK;
}

}  // namespace

double box_distance2(const double box[6], const Vec3& p) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
        const double lo = box[2 * a], hi = box[2 * a + 1];
        const double d = p[a] < lo ? lo - p[a] : p[a] > hi ? p[a] - hi : 0.0;
        d2 += d * d;
    }
    return d2;
}

Status register_goal_sphere(Connection& conn) {
    const std::string name(kGoalSphereFunction);
    const int rc =
        sqlite3_rtree_query_callback(conn.handle(), name.c_str(), goal_sphere, nullptr, nullptr);
    return conn.check(rc, cat("cannot register the R*Tree function ", name));
}

}  // namespace reachdb::db
