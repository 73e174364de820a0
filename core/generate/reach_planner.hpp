#pragma once
// The joint-space path of one reach, from the standing configuration to the
// goal posture. Natural reaches move the hand on a nearly straight line
// (Morasso 1981) and curve only where the body is in the way, so the planner
// first tracks the straight palm line with whole-body IK; when a state on it
// collides, tips the balance or breaks a leg limit, it tracks the least
// curved palm path around the obstacle that stays clear (a quadratic Bezier
// bulging off the line); only when none does it fall back to RRT-Connect
// (Kuffner & LaValle 2000, OMPL) in the active joint space, then shortcuts
// and smooths the path.
#include <cstdint>
#include <optional>
#include <vector>

#include "core/generate/whole_body_ik.hpp"

namespace reachdb {

struct PlannerOptions {
    double waypoint_spacing_m = 0.04;     // palm distance between tracked waypoints
    int tracking_iterations = 10;         // IK iterations per waypoint, warm-started
    double tracking_tolerance_m = 0.003;  // a waypoint further off the line breaks tracking
    int rrt_max_iterations = 4000;        // planner loop budget: deterministic, not a clock
    double rrt_range = 0.25;              // RRT-Connect step, config-space units (rad, m)
    double check_resolution = 0.03;       // config-space step between validity checks
    int shortcut_attempts = 40;
    int smoothing_passes = 3;  // corner cuts of the shortcut path
    // Detours: the control point of the palm curve moves off the line's
    // midpoint in detour_directions directions around it, by detour_steps
    // equal steps up to a bulge (largest distance of the curve from the line)
    // of max_detour_fraction of the line's length, at least min_max_detour_m.
    int detour_directions = 8;
    int detour_steps = 6;
    double max_detour_fraction = 0.35;
    double min_max_detour_m = 0.12;
    // A tracked waypoint further off its path than the tracking tolerance
    // gets up to this many more IK iterations before it counts as off the path
    // (a lagging waypoint makes a kink in the palm path and the speed profile).
    int catch_up_iterations = 10;
    // A waypoint whose solve moves a DOF further than this from the previous
    // one (the redundant arm changing its solution) is reached through
    // intermediate states: configurations interpolated between the two, each
    // projected back onto the palm path by IK, so the palm stays on the path
    // while the joints reconfigure.
    double max_waypoint_jump = 0.15;  // rad, or m for the pelvis translation

    Status validate() const;
};

// What a valid state must keep.
struct StateConstraints {
    double clearance_margin_m = 0.005;  // between non-adjacent capsules
    double min_com_margin_m = 0.0;      // COM projection inside the support polygon
    double leg_limit_tolerance_rad = 1e-6;
};

struct StateCheck {
    bool valid = false;
    double clearance_m = 0;
    double com_margin_m = 0;
    double leg_limit_violation_rad = 0;
    bool feet_planted = false;
};
StateCheck check_state(const ReachBody& body, const ActiveConfig& config,
                       const StateConstraints& c);

enum class PathKind {
    kStraight,  // the straight palm line
    kDetour,    // a curved palm path around the body, tracked by IK
    kPlanned,   // RRT-Connect in joint space
};

// The palm path of a tracking, s in [0, 1]: the straight line from `from` to
// `to`, or the quadratic Bezier curve through the control point `via`.
struct PalmCurve {
    Vec3 from = Vec3::Zero(), to = Vec3::Zero();
    std::optional<Vec3> via;

    Vec3 at(double s) const;
    double length_m() const;
};

struct StraightTrack {
    std::vector<ActiveConfig> configs;  // start, waypoints..., goal posture
    IkResult goal;                      // the refined goal posture
    bool on_line = true;                // every waypoint within tracking tolerance
    bool all_valid = true;              // every waypoint passes check_state
};

// Tracks the straight palm line (rotation slerped alongside) from the
// configuration `start` to the target, then refines the goal posture.
StraightTrack track_straight_line(const ReachBody& body, const ActiveConfig& start,
                                  const IkTarget& goal, const ActiveConfig& comfort,
                                  const IkOptions& ik, const PlannerOptions& options,
                                  const StateConstraints& constraints);

// The same along any palm curve ending at goal.palm_ws; with
// stop_when_invalid, returns at the first waypoint that fails check_state or
// the tracking tolerance (all_valid or on_line false, goal not converged).
StraightTrack track_palm_curve(const ReachBody& body, const ActiveConfig& start,
                               const IkTarget& goal, const ActiveConfig& comfort,
                               const IkOptions& ik, const PlannerOptions& options,
                               const StateConstraints& constraints, const PalmCurve& curve,
                               bool stop_when_invalid);

// The least curved detour (smallest bulge first) whose every waypoint is on
// its curve and valid and whose goal posture converges and is valid; none
// when every candidate up to the largest bulge is blocked.
std::optional<StraightTrack> track_detour(const ReachBody& body, const ActiveConfig& start,
                                          const IkTarget& goal, const ActiveConfig& comfort,
                                          const IkOptions& ik, const PlannerOptions& options,
                                          const StateConstraints& constraints);

// RRT-Connect from start to goal with a deterministic sampler seeded by
// `seed` and an iteration budget, then shortcut and smoothing. Empty when no
// path was found within the budget.
std::vector<ActiveConfig> plan_joint_path(const ReachBody& body, const ActiveConfig& start,
                                          const ActiveConfig& goal, const PlannerOptions& options,
                                          const StateConstraints& constraints, std::uint64_t seed);

}  // namespace reachdb
