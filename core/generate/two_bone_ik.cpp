#include "core/generate/two_bone_ik.hpp"

#include <algorithm>
#include <cmath>

namespace reachdb {

TwoBoneResult solve_two_bone(const TwoBoneInput& in) {
    const double a = in.upper_m, b = in.lower_m;
    const Vec3 to_target = in.target_ws - in.root_ws;
    double d = to_target.norm();
    // Relative slack on a fully stretched chain: the standing legs are
    // straight, and rounding must not turn them into "unreachable".
    constexpr double kStretchTolerance = 1e-9;
    const double max_d = a + b, min_d = std::abs(a - b);
    TwoBoneResult r;
    r.reached = d <= max_d * (1 + kStretchTolerance) && d >= min_d * (1 - kStretchTolerance);
    d = std::clamp(d, min_d, max_d);
    constexpr double kDegenerateM = 1e-12;  // root on the target: no direction
    const Vec3 u = to_target.norm() > kDegenerateM ? Vec3(to_target.normalized()) : Vec3(0, -1, 0);
    Vec3 side = in.pole_ws - in.pole_ws.dot(u) * u;
    if (side.norm() < kDegenerateM) side = u.unitOrthogonal();
    side.normalize();
    // Angle at the root between the upper bone and the root-target line.
    const double cos_root = std::clamp((a * a + d * d - b * b) / (2 * a * d), -1.0, 1.0);
    const double sin_root = std::sqrt(1 - cos_root * cos_root);
    r.mid_ws = in.root_ws + a * (cos_root * u + sin_root * side);
    r.end_ws = in.root_ws + d * u;
    r.side_ws = side;
    return r;
}

}  // namespace reachdb
