#pragma once
// How a reach reads to a person watching (issue 13): where the head looks,
// which way the trunk leans, what the free arm does, how bent the knees are
// and whether the hand comes to rest. Measured on a motion's dense frames
// alone, so ground-truth and network motions are judged the same way,
// whatever made them. A left-hand motion is measured as its mirror image
// (core/mirror.hpp), the right-hand reach every figure below speaks of.
#include "core/motion.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

// Movement onset: the first frame whose step to the next exceeds this
// fraction of the largest step's speed, a common onset criterion of reach
// kinematics (high enough to ignore solver jitter, low enough to catch the
// start of a minimum-jerk bell: 5 % of its peak is reached at 6 % of the time).
inline constexpr double kOnsetFractionOfPeak = 0.05;
// A head whose facing turns slower than this at its fastest has not moved
// (float pose vectors turn a still head by ~1e-5 rad/s).
inline constexpr double kStillHeadRadps = deg_to_rad(1.0);
// The free arm reads as hanging while its upper arm is this close to the
// world vertical (issue 13: "within 20 deg of hanging vertically").
inline constexpr double kHangingArmRad = deg_to_rad(20.0);
// A trunk lean below this has no direction worth judging (issue 13 judges
// the lean direction of reaches "with trunk motion above 5 deg").
inline constexpr double kTrunkLeanJudgedRad = deg_to_rad(5.0);
// Counter-motion of the free arm is its own swing, apart from where the
// trunk carries it, of at least this much, or at least as much as the arm is
// beyond hanging (kHangingArmRad) where that is less: a rigidly carried arm
// has none, and an arm that starts to swing away as it leaves the hanging
// cone is already in counter-motion.
inline constexpr double kDeliberateSwingRad = deg_to_rad(5.0);
// The settled end: the last stretch of the motion over which the palm must
// stay on the goal (issue 13: "within 1 mm of the goal over the last 0.1 s").
inline constexpr double kEndWindowS = 0.1;

struct NaturalnessMetrics {
    // Gaze. Angle between the head's facing (head_forward_ws) and the line
    // from the mid-eye point (mid_eye_ws) to the goal, at the last frame.
    double head_goal_angle_end_rad = NAN;
    // Onsets (kOnsetFractionOfPeak), seconds from the first frame, to one
    // frame's resolution: of the head's facing direction (NaN when the head
    // never turns faster than kStillHeadRadps) and of the palm centre.
    double gaze_onset_s = NAN;
    double hand_onset_s = NAN;
    bool gaze_leads = false;  // the head starts turning at least a frame before the hand moves

    // Trunk: the largest angle of the chest's (Spine2) up-axis from its
    // first-frame direction, and the angle on the floor between that lean's
    // horizontal direction (the up-axis change at the largest lean) and the
    // horizontal direction from the first frame's Hips to the goal; <= 90 deg
    // is toward the goal. NaN below kTrunkLeanJudgedRad.
    double trunk_lean_rad = 0;
    double trunk_lean_goal_angle_rad = NAN;

    // The free (non-reaching) arm: the largest angle of its upper arm
    // (shoulder to elbow) from the world down over the frames, and whether
    // every frame either hangs within kHangingArmRad or swings in
    // counter-motion: the upper arm's own swing (its direction against the
    // first frame's carried along by the chest's rotation since, at least
    // kDeliberateSwingRad or the excess over kHangingArmRad) points away from the goal on the floor
    // (more than 90 deg from the Hips-to-goal direction). An arm frozen to a leaning trunk is
    // neither: it follows the chest and points along the torso.
    double free_arm_from_vertical_max_rad = 0;
    bool free_arm_natural = true;

    // Knees: flexion is the rotation angle of the Leg joint's local rotation
    // (0 straight, exactly 0 when the solver locks it). The smallest over
    // every frame and both legs; the mean of both at the last frame; the
    // larger change of the two from frame 0 to frame 1.
    double knee_flexion_min_rad = 0;
    double knee_flexion_end_rad = 0;
    double knee_first_step_rad = 0;

    // The end: the palm speed over the last frame step, and the largest palm
    // distance from the goal over the last kEndWindowS.
    double end_palm_speed_mps = 0;
    double end_drift_m = 0;

    double peak_palm_speed_mps = 0;  // the largest frame-to-frame palm speed
    double duration_s = 0;
};

// `skeleton` is the motion's (make_skeleton(motion.params.height_m)). Fails
// on a motion with fewer than two frames or a bad pose vector.
Result<NaturalnessMetrics> measure_naturalness(const Skeleton& skeleton, const Motion& motion);

}  // namespace reachdb
