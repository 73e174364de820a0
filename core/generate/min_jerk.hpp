#pragma once
// Minimum-jerk point-to-point timing (Flash & Hogan, "The coordination of arm
// movements", J. Neurosci. 1985): x(t) = x0 + (xf - x0)(10 tau^3 - 15 tau^4 + 6 tau^5).

namespace reachdb {

// Peak speed over mean speed of the minimum-jerk profile: 30/16.
inline constexpr double kMinJerkPeakOverMean = 1.875;

// Fraction of the distance covered at tau = t / T, tau clamped to [0, 1].
double min_jerk_fraction(double tau);
// d(fraction)/d(tau): 30 tau^2 (1 - tau)^2, peak 1.875 at tau = 0.5.
double min_jerk_rate(double tau);
// Duration for a path of length_m whose peak speed is peak_speed_mps: T = 1.875 L / v.
double min_jerk_duration_s(double length_m, double peak_speed_mps);

}  // namespace reachdb
