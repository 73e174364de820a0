#include "core/generate/reach_timing.hpp"

#include <algorithm>
#include <cmath>

#include "core/generate/min_jerk.hpp"
#include "core/text.hpp"

namespace reachdb {

Status ReachTimingOptions::validate() const {
    for (double v : {fitts_intercept_s, fitts_slope_s_per_bit, settle_s})
        if (!std::isfinite(v) || v < 0 || v > 2)
            return Error{cat("timing constant ", v, " s is out of range: valid is 0 to 2 s")};
    if (!std::isfinite(fitts_width_m) || fitts_width_m <= 0 || fitts_width_m > 1)
        return Error{
            cat("Fitts target width ", fitts_width_m, " m is out of range: valid is (0, 1] m")};
    if (!std::isfinite(trunk_lead_fraction) || trunk_lead_fraction < 0 || trunk_lead_fraction >= 1)
        return Error{cat("trunk lead ", trunk_lead_fraction,
                         " is out of range: valid is 0 to below 1 of the hand's travel")};
    return {};
}

double ReachTiming::hand_phase(double t) const {
    return hand_s > 0 ? std::clamp((t - lead_s) / hand_s, 0.0, 1.0) : (t >= lead_s ? 1.0 : 0.0);
}

double ReachTiming::trunk_phase(double t) const {
    return std::min(1.0, hand_phase(t) / (1 - trunk_lead_fraction));
}

double ReachTiming::peak_speed_mps(double path_m) const {
    return hand_s > 0 ? kMinJerkPeakOverMean * path_m / hand_s : 0.0;
}

double fitts_duration_s(double path_m, const ReachTimingOptions& o) {
    const double bits = std::max(0.0, std::log2(2 * path_m / o.fitts_width_m));
    return o.fitts_intercept_s + o.fitts_slope_s_per_bit * bits;
}

ReachTiming plan_reach_timing(double path_m, double velocity_mps, double lead_s,
                              const ReachTimingOptions& o) {
    ReachTiming t;
    t.lead_s = lead_s;
    t.hand_s = std::max(min_jerk_duration_s(path_m, velocity_mps), fitts_duration_s(path_m, o));
    t.settle_s = o.settle_s;
    t.trunk_lead_fraction = o.trunk_lead_fraction;
    return t;
}

}  // namespace reachdb
