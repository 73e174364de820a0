#pragma once
// Anatomical range of motion of every joint, as Tait-Bryan angles of its
// local rotation (axes in the T-pose frame). Sources: AAOS, Joint Motion:
// Method of Measuring and Recording (1965); see docs/skeleton.md.
#include "core/euler.hpp"
#include "core/pose.hpp"

namespace reachdb {

struct JointLimits {
    EulerOrder order;     // local rotation = R(order[0], a0) R(order[1], a1) R(order[2], a2)
    EulerAngles min_rad;  // per angle of the order
    EulerAngles max_rad;
};

const JointLimits& joint_limits(int joint);

// Whether the principal Euler angles of a local rotation (euler_from_quat)
// lie inside its joint's range by a clear margin (1e-9), decided without
// trigonometry. False means "not sure", never "outside".
bool clearly_inside_limits(int joint, const Quat& local);

// Whether the principal Euler angles of a local rotation lie inside its
// joint's box widened by tolerance_rad (clearly_inside_limits first, then
// the decomposition). Inside means no violation; outside may still be in
// range through the other equivalent triple (limit_violation_rad decides).
bool principal_angles_in_box(int joint, const Quat& local, double tolerance_rad = 0);

// How far (radians) a local rotation lies outside its joint's range; 0 inside.
double limit_violation_rad(int joint, const Quat& local);
// The largest violation over all joints of a pose, and the joint (-1 if none).
struct PoseLimitViolation {
    double angle_rad = 0;
    int joint = -1;
};
PoseLimitViolation limit_violation(const Pose& pose);

// Of the equivalent angle triples of a local rotation, the one least outside
// its joint's range (the triple clamp_to_limits clamps).
EulerAngles angles_nearest_range(int joint, const Quat& local);

// The nearest rotation inside the range, by clamping each angle.
Quat clamp_to_limits(int joint, const Quat& local);
Pose clamp_to_limits(const Pose& pose);

}  // namespace reachdb
