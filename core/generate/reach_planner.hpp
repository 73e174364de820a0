#pragma once
// The joint-space path of one reach, from the standing configuration to the
// goal posture. Natural reaches move the hand on a nearly straight line
// (Morasso 1981), so the planner first tracks the straight palm line with
// whole-body IK; only when a state on it collides, tips the balance or breaks
// a leg limit does it fall back to RRT-Connect (Kuffner & LaValle 2000, OMPL)
// in the active joint space, then shortcuts and smooths the path.
#include <cstdint>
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

enum class PathKind { kStraight, kPlanned };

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

// RRT-Connect from start to goal with a deterministic sampler seeded by
// `seed` and an iteration budget, then shortcut and smoothing. Empty when no
// path was found within the budget.
std::vector<ActiveConfig> plan_joint_path(const ReachBody& body, const ActiveConfig& start,
                                          const ActiveConfig& goal, const PlannerOptions& options,
                                          const StateConstraints& constraints, std::uint64_t seed);

}  // namespace reachdb
