#pragma once
// Motion queries: ranges over parameters and metrics, goal positions inside a
// box, within a radius or the k nearest, source / hand / model / sweep / tags, order
// and limit. SQL is built only from the known fields below, values always
// bound as parameters: a query never carries user SQL.
//
// Goal queries use the R*Tree (float32 boxes) for candidates and test the
// exact REAL goal columns. Radius and k-nearest queries use the R*Tree query
// function of db/goal_sphere.hpp, which visits goals nearest first: a radius
// query reads only the nodes the sphere touches, and k nearest reads goals in
// that order until the next one's box is farther than the k-th goal found.
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/math.hpp"
#include "core/motion.hpp"
#include "core/result.hpp"
#include "db/library.hpp"

namespace reachdb::db {

enum class QueryField {
    kId,
    kHeight,
    kVelocity,
    kDuration,
    kFps,
    kFrameCount,
    kSeed,
    kGoalX,
    kGoalY,
    kGoalZ,
    kGoalDistance,  // distance of the goal to GoalNear::point_ws: order only
    // The metrics, in kMetricColumns order (db/motion_columns.hpp), from
    // kFirstMetric on; a metric added there is metric_field(i) and is found
    // by its query name without an enumerator here.
    kHandPositionError,
    kHandRotationError,
    kMinClearance,
    kMaxFootSlide,
    kLimitViolation,
    kComMargin,
    kJerk,
    kPathStraightness,
    // Network motions: the residuals before IK post-processing (schema 5).
    kUncorrectedHandPositionError,
    kUncorrectedHandRotationError,
    kUncorrectedFootSlide,
};
inline constexpr QueryField kFirstMetric = QueryField::kHandPositionError;
// The field of kMetricColumns[metric_index].
inline QueryField metric_field(int metric_index) {
    return static_cast<QueryField>(static_cast<int>(kFirstMetric) + metric_index);
}

struct QueryFieldInfo {
    QueryField field;
    std::string_view name;    // as written on the command line: "height", "goal-error"
    std::string_view column;  // motions column
    std::string_view unit;
    double MotionMetrics::*metric = nullptr;  // the metric a metric field reads
};

// The parameters, then the metrics of kMetricColumns, then distance.
std::span<const QueryFieldInfo> query_fields();
const QueryFieldInfo& field_info(QueryField field);
// "unknown query field 'x': valid are id, height, ..." for a name not listed.
Result<QueryField> parse_query_field(std::string_view name);
// Field names joined by ", " for messages and help.
std::string query_field_names();

// Inclusive; an open end is infinite. A range on a metric leaves out motions
// where the metric was not measured (NULL).
struct QueryRange {
    QueryField field = QueryField::kHeight;
    double min = -INFINITY;
    double max = INFINITY;
};

struct GoalBox {
    Vec3 min_ws = Vec3::Zero();  // start frame, metres
    Vec3 max_ws = Vec3::Zero();
};

// Goals near a point: within radius_m, or the k nearest (exactly one of the two).
struct GoalNear {
    Vec3 point_ws = Vec3::Zero();  // start frame, metres
    std::optional<double> radius_m;
    std::optional<int64_t> k;
};

inline constexpr int64_t kMaxNearestK = 100000;

struct Query {
    std::vector<QueryRange> ranges;
    std::optional<GoalBox> goal_box;
    std::optional<GoalNear> goal_near;
    std::optional<MotionSource> source;
    std::optional<Hand> hand;
    std::optional<std::string> model;    // id or name
    std::optional<std::string> sweep;    // name (a name may be "1")
    std::optional<int64_t> sweep_id;     // id
    std::vector<std::string> tags;       // all of them
    std::optional<QueryField> order_by;  // default: distance with goal_near, else id
    bool descending = false;
    std::optional<int64_t> limit;

    Status validate() const;
};

// A motion row without its frames; its columns are those of
// db/motion_columns.hpp.
struct MotionSummary {
    int64_t id = 0;
    MotionSource source = MotionSource::kGroundTruth;
    Hand hand = Hand::kRight;
    int64_t skeleton_id = 0;
    std::optional<int64_t> model_id, sweep_id, seed;
    double height_m = NAN, velocity_mps = NAN;
    Vec3 goal_ws = Vec3::Constant(NAN);
    Quat goal_rot = Quat(NAN, NAN, NAN, NAN);
    double duration_s = NAN, fps = NAN;
    int64_t keyframe_count = 0, frame_count = 0;
    std::string created_at;            // ISO 8601 UTC
    std::optional<int64_t> gen_index;  // generated motions: index i, made from (seed, i) alone
    std::optional<bool> validation;    // generated motions: in the held-out validation split
    MotionMetrics metrics;
    double goal_distance_m = NAN;  // to GoalNear::point_ws when the query has one

    double value(QueryField field) const;
};

Result<std::vector<MotionSummary>> run_query(Library& library, const Query& query);

}  // namespace reachdb::db
