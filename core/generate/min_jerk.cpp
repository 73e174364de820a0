#include "core/generate/min_jerk.hpp"

#include <algorithm>

namespace reachdb {

double min_jerk_fraction(double tau) {
    const double t = std::clamp(tau, 0.0, 1.0);
    return t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
}

double min_jerk_rate(double tau) {
    const double t = std::clamp(tau, 0.0, 1.0);
    return 30.0 * t * t * (1.0 - t) * (1.0 - t);
}

double min_jerk_duration_s(double length_m, double peak_speed_mps) {
    return kMinJerkPeakOverMean * length_m / peak_speed_mps;
}

}  // namespace reachdb
