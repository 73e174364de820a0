#pragma once
// Whole-body IK for the right palm: weighted damped least squares over the
// active DOFs of core/generate/reach_body.hpp (Wampler 1986; Buss, "Introduction
// to Inverse Kinematics with Jacobian Transpose, Pseudoinverse and Damped
// Least Squares methods", 2004), joint limits as hard bounds (active set:
// a DOF pushed against its bound leaves the solve), a null-space pull toward
// a comfortable posture, and a balance task that keeps the centre of mass
// over the feet.
#include "core/generate/reach_body.hpp"

namespace reachdb {

struct IkOptions {
    double position_tolerance_m = 0.0002;
    double rotation_tolerance_rad = deg_to_rad(0.1);
    int max_iterations = 80;
    double damping_m = 0.01;         // lambda of the damped least squares
    double rotation_scale_m = 0.15;  // weight of a radian of hand rotation error, in metres
    double max_step_rad = 0.2;       // largest change of one DOF per iteration
    // Relative mobility of each DOF group: the arm does most of the work, the
    // trunk (pelvis, spine) joins as trunk_use rises (0..1, per target).
    double arm_weight = 1.0;
    double clavicle_weight =
        0.1;  // the shoulder girdle joins late: no shrug for what the arm can do
    double spine_weight = 0.35;
    double pelvis_rotation_weight = 0.15;
    double pelvis_translation_weight = 0.05;  // per metre
    // Floor of trunk_use. The shoulder's Euler order (Y, Z, X) is near gimbal
    // lock with the arm hanging, so the arm alone moves the hand forward badly
    // at the start; this much trunk freedom keeps the tracking smooth (near
    // reaches bend the trunk a few degrees; 0 makes 2 % of them kink).
    double min_trunk_use = 0.005;
    double null_space_gain = 0.02;  // per iteration, toward the comfort posture
    double com_margin_m = 0.01;     // the balance task engages below this support margin
    // Self-collision avoidance: pairs of capsules nearer than this push apart
    // (Maciejewski & Klein 1985 style distance rows), at most max_collision_rows.
    double clearance_target_m = 0.008;
    int max_collision_rows = 2;
    // Converged only when no pair is nearer than clearance_target_m either:
    // lets a solve whose hand target is already met push the body apart
    // (the synthesis post-processing, core/nn/ik_correction.cpp). Off for the generator.
    bool require_clearance = false;
    double leg_limit_tolerance_rad = 1e-6;  // a step that bends a leg joint further is shortened
    // The planted legs' soft zone (plant_legs, reach_body.hpp): knees never lock straight.
    double leg_soft_zone_m = kKneeSlackM;

    Status validate() const;
};

struct IkTarget {
    Vec3 palm_ws = Vec3::Zero();      // palm centre, world space, metres
    Quat hand_ws = Quat::Identity();  // RightHand frame, world space
    double trunk_use = 1.0;           // 0: arm only (near targets) .. 1: full trunk
};

struct IkResult {
    ActiveConfig config;
    double position_error_m = INFINITY;
    double rotation_error_rad = INFINITY;
    double com_margin_m = -INFINITY;
    int iterations = 0;
    bool converged = false;  // both errors within tolerance, feet planted
};

// Solves from `seed`; legs stay within their ranges throughout (a step that
// would break one moves the pelvis less). for at most max_iterations (IkOptions::max_iterations
// when negative). `comfort` is the null-space rest posture.
IkResult solve_whole_body_ik(const ReachBody& body, const IkTarget& target,
                             const ActiveConfig& seed, const ActiveConfig& comfort,
                             const IkOptions& options, int max_iterations = -1);

// Palm position and hand rotation errors of a body state against a target.
struct HandError {
    Vec3 position_m;    // target - palm, world space
    Vec3 rotation_rad;  // axis-angle from the hand to the target rotation, world space
};
HandError hand_error(const ReachBody& body, const WorldPose& world, const IkTarget& target);

}  // namespace reachdb
