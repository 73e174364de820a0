#pragma once
// One ground-truth reach motion (the paper's training data, section 2.3):
// standing start, whole-body IK goal posture with the trunk bending only
// toward the goal, a collision-free path (straight palm line, a detour or
// RRT-Connect where the body is in the way), timing (core/generate/
// reach_timing.hpp: gaze lead, minimum jerk no faster than Fitts's law, the
// trunk ahead of the hand, a settle), the head and free arm
// (core/generate/body_language.hpp), keyframes and dense frames.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "core/generate/body_language.hpp"
#include "core/generate/reach_planner.hpp"
#include "core/generate/reach_timing.hpp"
#include "core/motion.hpp"

namespace reachdb {

struct GenerateOptions {
    double fps = 30;                    // dense frame rate
    double clearance_margin_m = 0.005;  // self-collision clearance every frame keeps
    // Acceptance: the last frame's palm within these of the goal.
    double position_tolerance_m = 0.001;
    double rotation_tolerance_rad = deg_to_rad(0.5);
    // Acceptance: the palm speed of every frame within this fraction of the
    // planned peak of the minimum-jerk profile (measure_speed_profile). A
    // few tracked paths (about 0.1 %) keep a kink where the redundant arm
    // changes its solution and the palm stalls briefly; they are rejected.
    double max_speed_deviation = 0.05;
    // The trunk joins beyond trunk_onset of the arm's reach and is fully
    // free beyond trunk_full (Kaminski, Bock & Gentile 1995).
    double trunk_onset = 0.75;
    double trunk_full = 1.0;
    // Acceptance: goal postures a person avoids (Soechting & Flanders 1989;
    // docs/generator.md, "Arm posture"): the shoulder shrugged by more than
    // this, the elbow further than max_elbow_behind_h (fraction of height)
    // behind the chest, or a wrist angle within wrist_margin of its range's end.
    double max_shrug_rad = deg_to_rad(20);
    double max_elbow_behind_h = 0.05;
    double wrist_margin = 0.1;  // fraction of the wrist's range
    IkOptions ik;
    PlannerOptions planner;
    PelvisTravel pelvis;
    ReachTimingOptions timing;
    BodyLanguageOptions body_language;

    Status validate() const;
};

enum class RejectReason : int {
    kUnreachable,     // beyond arm plus lean, or the IK stalls far from it
    kIkNotConverged,  // close but not within tolerance
    kGoalCollision,   // the goal posture cannot keep the clearance
    kUnbalanced,      // the goal posture tips the COM out of the support polygon
    kLegLimits,       // planting the feet would break a leg joint's range
    kPlannerFailed,   // no collision-free path within the RRT budget
    kFrameCheck,      // a dense frame broke the clearance or another bound
    kUnnatural,       // the goal posture shrugs, pulls the elbow back or bends the wrist to its end
};
inline constexpr int kRejectReasonCount = 8;
std::string_view reject_reason_name(RejectReason reason);

struct Rejected {
    RejectReason reason;
    std::string detail;  // one line, the measured value that failed
};

struct ReachOutcome {
    std::variant<Motion, Rejected> result;
    PathKind path_kind = PathKind::kStraight;
    double trunk_use = 0;
    ReachTiming timing;  // of the accepted motion

    bool accepted() const { return std::holds_alternative<Motion>(result); }
    const Motion& motion() const { return std::get<Motion>(result); }
    const Rejected& rejected() const { return std::get<Rejected>(result); }
};

// The generator's goal posture for a request (docs/generator.md step 3):
// the straight palm line tracked from standing, the trunk leaning only
// toward the goal (lean_toward) where it can. `body` holds the bounds it was
// solved in; `track.goal.converged` says whether it reached the goal.
struct GoalPosture {
    ReachBody body;
    StraightTrack track;  // the tracked straight line ending at the goal posture
    IkTarget target;
};
GoalPosture solve_natural_goal_posture(const ReachBody& standing_body, const ReachParams& params,
                                       const GenerateOptions& options,
                                       const StateConstraints& constraints);

// Bad parameters or options are an Error; an unreachable or colliding reach is
// a Rejected outcome. `seed` drives the RRT fallback only.
Result<ReachOutcome> generate_reach(const ReachParams& params, const GenerateOptions& options,
                                    std::uint64_t seed = 0);

// The same for a prepared body (make_reach_body(params.height_m, options.pelvis)).
ReachOutcome generate_reach(const ReachBody& body, const ReachParams& params,
                            const GenerateOptions& options, std::uint64_t seed);

// Distance from the standing shoulder to the fully stretched palm, metres.
double arm_reach_m(const Skeleton& skeleton);

}  // namespace reachdb
