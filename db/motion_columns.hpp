#pragma once
// The columns of the motions table (all but id), in one table from which the
// store's INSERT, the SELECT of the store and of queries, their bind
// positions and their read-back are derived. Adding a quality metric is one
// row in kMetricColumns (and its computation in core/): its column is added
// by the migration to its since_version, and queries, info and check pick it
// up from here. tests/db/schema_test.cpp checks this table against PRAGMA
// table_info of a freshly created library.
#include <iterator>
#include <span>
#include <string>
#include <string_view>

#include "core/motion.hpp"
#include "core/result.hpp"
#include "db/sqlite.hpp"

namespace reachdb::db {

struct MotionSummary;

enum class ColumnType { kInteger, kReal, kText };

struct MetricColumn {
    std::string_view column;      // motions column, e.g. "hand_position_error_m"
    std::string_view query_name;  // as queries and the command line name it: "goal-error"
    std::string_view unit;        // for help and info, e.g. "m"
    double MotionMetrics::*field;
    int since_version;             // the schema version whose migration adds the column
    std::string_view output_name;  // in `reachdb query` CSV, JSON and table output
    int output_digits;             // after the point in the table
};

// In column order. Metrics of schema versions up to kWrittenSchemaVersion
// (db/schema.hpp) are in that version's migration text; later ones are added
// by migrate() from their row here (ALTER TABLE motions ADD COLUMN <column> REAL).
inline constexpr MetricColumn kMetricColumns[] = {
    {"hand_position_error_m", "goal-error", "m", &MotionMetrics::hand_position_error_m, 1,
     "goal_error_m", 4},
    {"hand_rotation_error_rad", "rotation-error", "rad", &MotionMetrics::hand_rotation_error_rad, 1,
     "rotation_error_rad", 4},
    {"min_clearance_m", "clearance", "m", &MotionMetrics::min_clearance_m, 1, "clearance_m", 4},
    {"max_foot_slide_m", "foot-slide", "m", &MotionMetrics::max_foot_slide_m, 1, "foot_slide_m", 4},
    {"limit_violation_rad", "limit-violation", "rad", &MotionMetrics::limit_violation_rad, 1,
     "limit_violation_rad", 4},
    {"com_margin_m", "com-margin", "m", &MotionMetrics::com_margin_m, 1, "com_margin_m", 4},
    {"jerk_mps3", "jerk", "m/s^3", &MotionMetrics::jerk_mps3, 1, "jerk_mps3", 2},
    {"path_straightness", "straightness", "", &MotionMetrics::path_straightness, 1, "straightness",
     3},
    {"uncorrected_hand_position_error_m", "uncorrected-goal-error", "m",
     &MotionMetrics::uncorrected_hand_position_error_m, 5, "uncorrected_goal_error_m", 4},
    {"uncorrected_hand_rotation_error_rad", "uncorrected-rotation-error", "rad",
     &MotionMetrics::uncorrected_hand_rotation_error_rad, 5, "uncorrected_rotation_error_rad", 4},
    {"uncorrected_foot_slide_m", "uncorrected-foot-slide", "m",
     &MotionMetrics::uncorrected_foot_slide_m, 5, "uncorrected_foot_slide_m", 4},
    {"head_goal_angle_rad", "head-goal-angle", "rad", &MotionMetrics::head_goal_angle_rad, 7,
     "head_goal_angle_rad", 3},
    {"peak_hand_speed_mps", "peak-speed", "m/s", &MotionMetrics::peak_hand_speed_mps, 7,
     "peak_speed_mps", 3},
    {"end_hand_speed_mps", "end-speed", "m/s", &MotionMetrics::end_hand_speed_mps, 7,
     "end_speed_mps", 4},
};
inline constexpr int kMetricCount = static_cast<int>(std::size(kMetricColumns));

// One motions column: its name and type, how a MotionSummary binds it and
// reads it back. Metric columns carry their field instead of functions.
struct MotionColumn {
    std::string_view name;
    ColumnType type;
    void (*bind)(Statement& s, int index, const MotionSummary& row) = nullptr;
    Status (*read)(const Statement& s, int col, MotionSummary& row) = nullptr;
    double MotionMetrics::*metric = nullptr;
};

// Every motions column but id: the parameter columns, then the metrics.
std::span<const MotionColumn> motion_columns();

// "m.source, m.skeleton_id, ...": the columns in motion_columns() order,
// each with the table alias given.
std::string motion_select_list(std::string_view alias);
// INSERT INTO motions (<columns>) VALUES (?1, ..., ?n).
const std::string& motion_insert_sql();
// Bind row to parameters 1..n of motion_insert_sql().
void bind_motion_columns(Statement& s, const MotionSummary& row);
// Read the columns of motion_select_list() starting at result column first;
// unknown source or hand text is a corrupt library.
Status read_motion_columns(const Statement& s, int first, MotionSummary& row);

// SQL adding the metric columns whose since_version is version (empty when none).
std::string added_metric_columns_sql(int version);

}  // namespace reachdb::db
