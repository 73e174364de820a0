#pragma once
// What the hand does not need but a person does: the head turns toward the
// target ahead of the hand, and the free arm hangs under gravity instead of
// riding the torso. Both act on joints the reaching hand does not depend on
// (Neck, Head, the left arm), so they are set per frame after the reaching
// body is solved and move the palm not at all. Sources: shared reference
// figures in docs/generator.md ("Body language").
#include "core/forward_kinematics.hpp"
#include "core/generate/reach_timing.hpp"
#include "core/math.hpp"
#include "core/pose.hpp"
#include "core/result.hpp"

namespace reachdb {

struct BodyLanguageOptions {
    // Gaze (Prablanc, Echallier, Komilis & Jeannerod 1979: gaze onset leads
    // hand onset by about 50-150 ms; Land 2006).
    double gaze_lead_s = 0.15;
    // Gaze shifts up to this angle are taken by the eyes alone; of the rest,
    // the head takes head_share (Freedman & Sparks 1997; Stahl 1999), so the
    // head ends about 10-15 deg off the line to the target.
    double eye_only_rad = deg_to_rad(8);
    double head_share = 0.9;
    // The head's turn lasts this much of the hand's travel after it starts
    // (it arrives before the hand), at least min_head_turn_s.
    double head_turn_fraction = 0.6;
    double min_head_turn_s = 0.3;
    // The free upper arm follows this fraction of the trunk's rotation (its
    // muscle tone); the rest of the time it hangs where gravity holds it.
    double free_arm_follow = 0.1;

    Status validate() const;
};

// The head's world rotation at the end of a reach: turned from `start_ws`
// toward the goal by the head's share of the gaze shift, no roll. `eye_ws`
// is the mid-eye point.
Quat gaze_end_rotation_ws(const Quat& start_ws, const Vec3& eye_ws, const Vec3& goal_ws,
                          const BodyLanguageOptions& options);

// Sets Neck and Head so that the head's world rotation is `head_ws` as far
// as the cervical ranges allow (each joint takes half of the turn, clamped
// to its range).
void set_head_rotation(Pose& pose, const Quat& head_ws);

// How the free (left) upper arm moves with the trunk: it keeps its world
// rotation of the standing pose (`standing_arm_ws`) but for `follow` of the
// trunk's turn since standing (`chest_turn_ws`, the Spine2 world rotation
// times its standing inverse), so it hangs. Where hanging would put it
// through the body (a trunk bent sideways or far forward leaves the
// shoulder above the flank or the thigh), `counter_swing` > 0 instead
// carries it with the trunk and swings it further away from the goal (along
// the horizontal unit `away_ws`) by counter_swing times the trunk's carry
// angle: the counterbalancing arm of a far reach. Forearm and hand keep
// their local rotations; clamped to the shoulder's range.
struct FreeArm {
    Quat standing_arm_ws = Quat::Identity();
    double follow = 0;
    double counter_swing = 0;
    Vec3 away_ws = Vec3::Zero();
};
void hang_free_arm(Pose& pose, const FreeArm& arm, const Quat& chest_turn_ws);

// The chest's (Spine2) world rotation of a pose.
Quat chest_rotation_ws(const Pose& pose);

// The head and free arm of one reach, planned once and set on every frame
// over the reaching body. The generator and the synthesis post-processing
// share it, so a synthesized reach looks and hangs as the ground truth does.
struct BodyLanguage {
    Quat head_start_ws = Quat::Identity(), head_end_ws = Quat::Identity();
    FreeArm free_arm;
    double head_turn_s = 0;

    // `reaching` at clip time t_s with its head and free arm set.
    Pose apply(const Pose& reaching, double t_s) const;
};

// The plan from the standing pose, the reaching body's end posture (its head
// still as at standing relative to the chest: near enough for the eyes'
// direction to the goal), the goal and the clip's timing. No counter-swing:
// the caller sets free_arm.counter_swing where hanging would touch the body.
BodyLanguage plan_body_language(const Skeleton& skeleton, const WorldPose& standing,
                                const WorldPose& end, const Vec3& goal_ws,
                                const ReachTiming& timing, const BodyLanguageOptions& options);

// The counter-swings the free arm tries, in order, when hanging would bring
// it within the clearance margin of the body.
inline constexpr double kCounterSwingSteps[] = {0.35, 0.6, 1.0};

}  // namespace reachdb
