#pragma once
// Tait-Bryan angles in any axis order, with frame-to-frame unwrapping.
// Eigen's Matrix::eulerAngles returns a different (flipped) equivalent
// triple than the one nearest a previous frame, so we decompose ourselves.
#include <array>

#include "core/math.hpp"

namespace reachdb {

// Three distinct principal axes (0 = X, 1 = Y, 2 = Z). The rotation is
// R = R(axes[0], a[0]) * R(axes[1], a[1]) * R(axes[2], a[2]), i.e. intrinsic
// rotations applied first about axes[0]; BVH "Zrotation Xrotation Yrotation"
// is the order {2, 0, 1}.
using EulerOrder = std::array<int, 3>;
using EulerAngles = Eigen::Vector3d;  // radians, one per axis of the order

bool is_valid_order(const EulerOrder& order);
Quat quat_from_euler(const EulerAngles& angles_rad, const EulerOrder& order);

// The decomposition with the middle angle in [-pi/2, pi/2], others in (-pi, pi].
EulerAngles euler_from_quat(const Quat& q, const EulerOrder& order);

// The two angle triples that describe q, each shifted by whole turns to lie
// nearest to reference_rad.
std::array<EulerAngles, 2> euler_solutions_near(const Quat& q, const EulerOrder& order,
                                                const EulerAngles& reference_rad);

// The equivalent angle triple (the two decompositions, each shifted by whole
// turns) closest to previous_rad: used to keep animation curves continuous.
EulerAngles euler_from_quat_near(const Quat& q, const EulerOrder& order,
                                 const EulerAngles& previous_rad);

}  // namespace reachdb
