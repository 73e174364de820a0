#pragma once
// Linear algebra types and quaternion helpers shared by all of reachdb.
// Conventions (docs/conventions.md): metres, seconds, radians; Y up,
// right-handed; the character faces +Z, its left is +X.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <numbers>

namespace reachdb {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;

inline constexpr double kPi = std::numbers::pi;
inline constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
inline constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

// Rotation of angle_rad about a principal axis (0 = X, 1 = Y, 2 = Z).
inline Quat axis_rotation(int axis, double angle_rad) {
    return Quat(Eigen::AngleAxisd(angle_rad, Vec3::Unit(axis)));
}

// The representative with w >= 0 of the same rotation.
inline Quat canonical(const Quat& q) {
    return q.w() < 0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

// Angle of the rotation that takes a to b, in [0, pi].
inline double rotation_angle_between(const Quat& a, const Quat& b) { return a.angularDistance(b); }

}  // namespace reachdb
