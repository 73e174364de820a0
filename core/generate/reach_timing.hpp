#pragma once
// When each part of a reach moves. The clip opens with the head alone (gaze
// leads the hand), then the palm travels its path on a minimum-jerk profile
// (Flash & Hogan 1985) whose duration honours the requested peak speed but
// never undercuts Fitts's law (Fitts 1954: MT = a + b log2(2D / W)), the
// trunk a little ahead of the hand (proximal segments lead), and the clip
// ends with the hand at rest on the goal while the body settles.
#include "core/result.hpp"

namespace reachdb {

struct ReachTimingOptions {
    // Fitts's law for reaching: a = 0.1-0.2 s, b = 0.1-0.15 s per bit
    // (docs/generator.md, "Timing"); W the goal's width.
    double fitts_intercept_s = 0.1;
    double fitts_slope_s_per_bit = 0.1;
    double fitts_width_m = 0.04;
    // The trunk reaches its end posture when the hand has this fraction of
    // its travel time still to go.
    double trunk_lead_fraction = 0.15;
    double settle_s = 0.15;  // the hand at rest on the goal at the end

    Status validate() const;
};

struct ReachTiming {
    double lead_s = 0;    // head alone, before the hand starts
    double hand_s = 0;    // the palm's travel
    double settle_s = 0;  // at rest on the goal
    double trunk_lead_fraction = 0;

    double duration_s() const { return lead_s + hand_s + settle_s; }
    // Normalised time of the hand's and the trunk's travel at clip time t, in [0, 1].
    double hand_phase(double t_s) const;
    double trunk_phase(double t_s) const;
    // Peak palm speed of the minimum-jerk travel over a path of path_m.
    double peak_speed_mps(double path_m) const;
};

// Shortest humanly plausible time for a reach of path_m (Fitts's law).
double fitts_duration_s(double path_m, const ReachTimingOptions& options);

// Peak speed velocity_mps where Fitts's law allows it, else slower.
ReachTiming plan_reach_timing(double path_m, double velocity_mps, double lead_s,
                              const ReachTimingOptions& options);

}  // namespace reachdb
