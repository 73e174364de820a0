#pragma once
// Quality figures of a reach motion (core/motion.hpp MotionMetrics), measured
// on its dense frames as stored (float pose vectors), so that generated and
// network motions are judged the same way.
#include <vector>

#include "core/generate/reach_body.hpp"
#include "core/motion.hpp"

namespace reachdb {

// Palm centre of every dense frame, world space. Fails on a bad pose vector.
Result<std::vector<Vec3>> palm_trajectory_ws(const Skeleton& skeleton, const Motion& motion);

Result<MotionMetrics> measure_motion(const ReachBody& body, const Motion& motion);

// How closely the palm speed follows the minimum-jerk bell of a travel that
// starts at start_s and lasts travel_s, over the motion's path length (Flash
// & Hogan 1985); still frames before and after count too. Speeds are central
// differences of the frames, compared with the same differences of the ideal
// arc length L * s((t - start) / T), so the frame rate's sampling does not
// count as error.
struct SpeedProfile {
    double peak_speed_mps = 0;          // largest central-difference palm speed
    double peak_error_fraction = 0;     // peak / ideal sampled peak - 1
    double max_deviation_fraction = 0;  // max |speed - ideal speed| / planned_peak_mps
};
SpeedProfile measure_speed_profile(const std::vector<Vec3>& palm_ws, double fps, double start_s,
                                   double travel_s, double planned_peak_mps);

}  // namespace reachdb
