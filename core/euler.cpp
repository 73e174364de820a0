#include "core/euler.hpp"

#include <cmath>

namespace reachdb {

bool is_valid_order(const EulerOrder& order) {
    for (int axis : order)
        if (axis < 0 || axis > 2) return false;
    return order[0] != order[1] && order[1] != order[2] && order[0] != order[2];
}

Quat quat_from_euler(const EulerAngles& angles_rad, const EulerOrder& order) {
    return axis_rotation(order[0], angles_rad[0]) * axis_rotation(order[1], angles_rad[1]) *
           axis_rotation(order[2], angles_rad[2]);
}

EulerAngles euler_from_quat(const Quat& q, const EulerOrder& order) {
    // Standard Tait-Bryan extraction; sign is +1 for cyclic orders (XYZ, YZX, ZXY).
    const int i = order[0], j = order[1], k = order[2];
    const double sign = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
    const Mat3 r = q.normalized().toRotationMatrix();
    const double sin_b = std::clamp(sign * r(i, k), -1.0, 1.0);
    EulerAngles angles;
    angles[1] = std::asin(sin_b);
    if (std::abs(sin_b) < 1.0 - 1e-12) {
        angles[0] = std::atan2(-sign * r(j, k), r(k, k));
        angles[2] = std::atan2(-sign * r(i, j), r(i, i));
    } else {
        // Gimbal lock: only a[0] +- a[2] is defined; put it all in a[0].
        angles[2] = 0.0;
        angles[0] = std::atan2(sign * r(k, j), r(j, j));
    }
    return angles;
}

namespace {
double nearest_turn(double angle_rad, double target_rad) {
    return angle_rad + 2.0 * kPi * std::round((target_rad - angle_rad) / (2.0 * kPi));
}
}  // namespace

std::array<EulerAngles, 2> euler_solutions_near(const Quat& q, const EulerOrder& order,
                                                const EulerAngles& reference_rad) {
    const EulerAngles first = euler_from_quat(q, order);
    std::array<EulerAngles, 2> solutions = {
        first, EulerAngles(first[0] + kPi, kPi - first[1], first[2] + kPi)};
    for (EulerAngles& s : solutions)
        for (int a = 0; a < 3; ++a) s[a] = nearest_turn(s[a], reference_rad[a]);
    return solutions;
}

EulerAngles euler_from_quat_near(const Quat& q, const EulerOrder& order,
                                 const EulerAngles& previous_rad) {
    const auto [a, b] = euler_solutions_near(q, order, previous_rad);
    return (a - previous_rad).squaredNorm() <= (b - previous_rad).squaredNorm() ? a : b;
}

}  // namespace reachdb
