#pragma once
// Analytic two-bone IK (law of cosines): where the middle joint of a chain
// root -> mid -> end goes so that the end lies on a target, bending toward a pole.
#include "core/math.hpp"

namespace reachdb {

struct TwoBoneInput {
    Vec3 root_ws;        // first joint (hip), world space, metres
    Vec3 target_ws;      // where the end joint (ankle) should be, world space
    Vec3 pole_ws;        // direction the middle joint (knee) bends toward, world space
    double upper_m = 0;  // root -> mid length
    double lower_m = 0;  // mid -> end length
};

struct TwoBoneResult {
    Vec3 mid_ws = Vec3::Zero();  // middle joint position, world space
    Vec3 end_ws = Vec3::Zero();  // end joint position: the target when reached
    // Unit direction from the root-end line toward the middle joint, at right
    // angles to the line: with the line it spans the chain's bending plane.
    Vec3 side_ws = Vec3::UnitZ();
    bool reached = false;  // false when the target is out of the chain's reach
};

// When the target is too far (or too near) the chain points at it, fully
// stretched (or folded), and reached is false.
TwoBoneResult solve_two_bone(const TwoBoneInput& in);

}  // namespace reachdb
