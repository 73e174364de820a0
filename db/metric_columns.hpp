#pragma once
// The quality metrics of core/motion.hpp as motions columns, in column order
// (schema versions 1 and 5): one table for the store, the queries and check.
#include <iterator>
#include <span>
#include <string_view>

#include "core/motion.hpp"

namespace reachdb::db {

struct MetricColumn {
    std::string_view column;  // motions column, e.g. "hand_position_error_m"
    double MotionMetrics::*field;
};

inline constexpr MetricColumn kMetricColumns[] = {
    {"hand_position_error_m", &MotionMetrics::hand_position_error_m},
    {"hand_rotation_error_rad", &MotionMetrics::hand_rotation_error_rad},
    {"min_clearance_m", &MotionMetrics::min_clearance_m},
    {"max_foot_slide_m", &MotionMetrics::max_foot_slide_m},
    {"limit_violation_rad", &MotionMetrics::limit_violation_rad},
    {"com_margin_m", &MotionMetrics::com_margin_m},
    {"jerk_mps3", &MotionMetrics::jerk_mps3},
    {"path_straightness", &MotionMetrics::path_straightness},
    {"uncorrected_hand_position_error_m", &MotionMetrics::uncorrected_hand_position_error_m},
    {"uncorrected_hand_rotation_error_rad", &MotionMetrics::uncorrected_hand_rotation_error_rad},
    {"uncorrected_foot_slide_m", &MotionMetrics::uncorrected_foot_slide_m},
};
inline constexpr int kMetricCount = static_cast<int>(std::size(kMetricColumns));

}  // namespace reachdb::db
