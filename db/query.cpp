#include "db/query.hpp"

#include <algorithm>
#include <cassert>
#include <variant>

#include "core/text.hpp"
#include "db/catalog.hpp"
#include "db/goal_sphere.hpp"
#include "db/motion_columns.hpp"

namespace reachdb::db {

namespace {

constexpr QueryFieldInfo kParameterFields[] = {
    {QueryField::kId, "id", "id", ""},
    {QueryField::kHeight, "height", "height_m", "m"},
    {QueryField::kVelocity, "velocity", "velocity_mps", "m/s"},
    {QueryField::kDuration, "duration", "duration_s", "s"},
    {QueryField::kFps, "fps", "fps", "1/s"},
    {QueryField::kFrameCount, "frames", "frame_count", ""},
    {QueryField::kSeed, "seed", "seed", ""},
    {QueryField::kGoalX, "goal-x", "goal_x", "m"},
    {QueryField::kGoalY, "goal-y", "goal_y", "m"},
    {QueryField::kGoalZ, "goal-z", "goal_z", "m"},
};
constexpr QueryFieldInfo kDistanceField = {QueryField::kGoalDistance, "distance", "", "m"};

// The named metric enumerators follow kMetricColumns.
static_assert(kMetricColumns[static_cast<int>(QueryField::kJerk) - static_cast<int>(kFirstMetric)]
                  .column == "jerk_mps3");
static_assert(kMetricColumns[static_cast<int>(QueryField::kUncorrectedFootSlide) -
                             static_cast<int>(kFirstMetric)]
                  .column == "uncorrected_foot_slide_m");

std::vector<QueryFieldInfo> all_fields() {
    std::vector<QueryFieldInfo> out(std::begin(kParameterFields), std::end(kParameterFields));
    for (int i = 0; i < kMetricCount; ++i) {
        const MetricColumn& m = kMetricColumns[i];
        out.push_back({metric_field(i), m.query_name, m.column, m.unit, m.field});
    }
    out.push_back(kDistanceField);
    return out;
}

// "m.id, m.source, ...": the summary's columns; then, in queries with a goal
// point, its squared distance, and (k nearest) the goal's R*Tree box, from
// which its visiting score follows.
const std::string& summary_columns() {
    static const std::string sql = cat("m.id, ", motion_select_list("m"));
    return sql;
}
int distance_column() { return 1 + static_cast<int>(motion_columns().size()); }
int box_column() { return distance_column() + 1; }

Result<MotionSummary> read_summary(const Statement& s, bool has_distance) {
    MotionSummary r;
    r.id = s.column_int(0);
    REACHDB_TRY(read_motion_columns(s, 1, r));
    if (has_distance) r.goal_distance_m = std::sqrt(s.column_double(distance_column()));
    return r;
}

// SQL text and its bound values, built together so every value is a parameter.
class SqlBuilder {
  public:
    std::string param(double v) {
        values_.emplace_back(v);
        return cat("?", values_.size());
    }
    std::string param(int64_t v) {
        values_.emplace_back(v);
        return cat("?", values_.size());
    }
    std::string param(std::string v) {
        values_.emplace_back(std::move(v));
        return cat("?", values_.size());
    }
    void where(std::string clause) { where_.push_back(std::move(clause)); }
    // Constraints the R*Tree answers (motion_goals g): MATCH and box bounds.
    void rtree(std::string clause) { rtree_.push_back(std::move(clause)); }
    bool has_rtree() const { return !rtree_.empty(); }
    std::string rtree_sql() const {
        std::string out;
        for (size_t i = 0; i < rtree_.size(); ++i) out += (i ? " AND " : "") + rtree_[i];
        return out;
    }

    std::string and_sql() const {
        std::string out;
        for (const auto& w : where_) out += " AND " + w;
        return out;
    }
    std::string where_sql() const {
        std::string out;
        for (size_t i = 0; i < where_.size(); ++i) out += (i ? " AND " : " WHERE ") + where_[i];
        return out;
    }
    void bind(Statement& s) const {
        for (size_t i = 0; i < values_.size(); ++i) {
            const int index = static_cast<int>(i + 1);
            std::visit([&](const auto& v) { s.bind(index, v); }, values_[i]);
        }
    }

  private:
    std::vector<std::variant<double, int64_t, std::string>> values_;
    std::vector<std::string> where_, rtree_;
};

}  // namespace

std::span<const QueryFieldInfo> query_fields() {
    static const std::vector<QueryFieldInfo> fields = all_fields();
    return fields;
}

const QueryFieldInfo& field_info(QueryField field) {
    for (const auto& f : query_fields())
        if (f.field == field) return f;
    assert(false && "every QueryField is listed in query_fields()");
    return query_fields()[0];
}

std::string query_field_names() {
    std::string out;
    for (const auto& f : query_fields()) out += (out.empty() ? "" : ", ") + std::string(f.name);
    return out;
}

Result<QueryField> parse_query_field(std::string_view name) {
    for (const auto& f : query_fields())
        if (f.name == name) return f.field;
    return Error{cat("unknown query field '", name, "': valid are ", query_field_names())};
}

double MotionSummary::value(QueryField field) const {
    switch (field) {
        case QueryField::kId:
            return static_cast<double>(id);
        case QueryField::kHeight:
            return height_m;
        case QueryField::kVelocity:
            return velocity_mps;
        case QueryField::kDuration:
            return duration_s;
        case QueryField::kFps:
            return fps;
        case QueryField::kFrameCount:
            return static_cast<double>(frame_count);
        case QueryField::kSeed:
            return seed ? static_cast<double>(*seed) : NAN;
        case QueryField::kGoalX:
            return goal_ws.x();
        case QueryField::kGoalY:
            return goal_ws.y();
        case QueryField::kGoalZ:
            return goal_ws.z();
        case QueryField::kGoalDistance:
            return goal_distance_m;
        default:
            return metrics.*field_info(field).metric;
    }
}

Status Query::validate() const {
    for (const QueryRange& r : ranges) {
        const auto& f = field_info(r.field);
        if (r.field == QueryField::kGoalDistance)
            return Error{
                "'distance' cannot be a range: use a goal radius (--goal-near with --radius)"};
        if (std::isnan(r.min) || std::isnan(r.max))
            return Error{
                cat("range of ", f.name, " has a NaN bound: valid are numbers or an open end")};
        if (r.min > r.max)
            return Error{cat("range of ", f.name, " is empty: minimum ", r.min,
                             " is above maximum ", r.max)};
    }
    if (goal_box) {
        if (!goal_box->min_ws.allFinite() || !goal_box->max_ws.allFinite())
            return Error{"goal box corners must be finite"};
        for (int a = 0; a < 3; ++a)
            if (goal_box->min_ws[a] > goal_box->max_ws[a])
                return Error{cat("goal box is empty along ", "xyz"[a], ": ", goal_box->min_ws[a],
                                 " is above ", goal_box->max_ws[a])};
    }
    if (goal_near) {
        if (!goal_near->point_ws.allFinite()) return Error{"goal point must be finite"};
        if (goal_near->radius_m.has_value() == goal_near->k.has_value())
            return Error{
                "a goal point needs exactly one of a radius or a count k of nearest goals"};
        if (goal_near->radius_m &&
            !(std::isfinite(*goal_near->radius_m) && *goal_near->radius_m > 0))
            return Error{
                cat("goal radius ", *goal_near->radius_m, " m is not positive and finite")};
        if (goal_near->k && (*goal_near->k < 1 || *goal_near->k > kMaxNearestK))
            return Error{cat("nearest count k = ", *goal_near->k,
                             " is out of range: valid is 1 to ", kMaxNearestK)};
    }
    if (order_by == QueryField::kGoalDistance && !goal_near)
        return Error{"ordering by distance needs a goal point (--goal-near)"};
    if (limit && *limit < 1) return Error{cat("limit ", *limit, " is not positive")};
    for (const auto& t : tags)
        if (t.empty()) return Error{"a tag filter is empty"};
    if (model && model->empty()) return Error{"the model filter is empty"};
    if (sweep && sweep->empty()) return Error{"the sweep filter is empty"};
    if (sweep && sweep_id) return Error{"a sweep is selected by its name or by its id, not both"};
    return {};
}

namespace {

// The SQL of a query, with the goal point's squared distance as an extra
// column when there is one. Goal boxes and spheres are answered by the
// R*Tree, which drives the loop (CROSS JOIN); the exact goal of each
// candidate is then tested on its motion row, which the summary reads anyway.
// k nearest: no ORDER BY; rows come in R*Tree score order (see
// goal_sphere.hpp) with the box columns, and run_query stops reading early.
Result<std::string> build_sql(Library& library, const Query& q, SqlBuilder& b) {
    std::string distance_sql;
    const bool knn = q.goal_near && q.goal_near->k;
    if (q.goal_near) {
        const Vec3& p = q.goal_near->point_ws;
        const std::string px = b.param(p.x()), py = b.param(p.y()), pz = b.param(p.z());
        distance_sql =
            cat("((m.goal_x - ", px, ") * (m.goal_x - ", px, ") + (m.goal_y - ", py,
                ") * (m.goal_y - ", py, ") + (m.goal_z - ", pz, ") * (m.goal_z - ", pz, "))");
        // The R*Tree's sphere; infinite for k nearest, which stops by itself.
        const double r = q.goal_near->radius_m.value_or(INFINITY);
        b.rtree(cat("g.id MATCH ", kGoalSphereFunction, "(", px, ", ", py, ", ", pz, ", ",
                    b.param(r), ")"));
        if (q.goal_near->radius_m) b.where(cat(distance_sql, " <= ", b.param(r * r)));
    }
    if (q.goal_box) {
        for (int a = 0; a < 3; ++a) {
            const char axis = "xyz"[a];
            const std::string lo = b.param(q.goal_box->min_ws[a]),
                              hi = b.param(q.goal_box->max_ws[a]);
            b.rtree(cat("g.max_", axis, " >= ", lo, " AND g.min_", axis, " <= ", hi));
            b.where(cat("m.goal_", axis, " BETWEEN ", lo, " AND ", hi));
        }
    }
    for (const QueryRange& r : q.ranges) {
        const std::string col = cat("m.", field_info(r.field).column);
        if (std::isfinite(r.min)) b.where(cat(col, " >= ", b.param(r.min)));
        if (std::isfinite(r.max)) b.where(cat(col, " <= ", b.param(r.max)));
        if (!std::isfinite(r.min) && !std::isfinite(r.max)) b.where(cat(col, " IS NOT NULL"));
    }
    if (q.source) b.where(cat("m.source = ", b.param(std::string(source_name(*q.source)))));
    if (q.hand) b.where(cat("m.hand = ", b.param(std::string(hand_name(*q.hand)))));
    if (q.model) {
        auto id = find_model(library, *q.model);
        if (!id) return id.error();
        if (!*id) return Error{cat("no model '", *q.model, "' in library '", library.path(), "'")};
        b.where(cat("m.model_id = ", b.param(**id)));
    }
    if (q.sweep || q.sweep_id) {
        auto id = q.sweep ? find_sweep(library, *q.sweep) : find_sweep_id(library, *q.sweep_id);
        if (!id) return id.error();
        if (!*id)
            return Error{
                cat("no sweep ",
                    q.sweep ? cat("named ", quote(*q.sweep)) : cat("with id ", *q.sweep_id),
                    " in library ", quote(library.path()),
                    " (a sweep is selected by its name or, separately, by its id)")};
        b.where(cat("m.sweep_id = ", b.param(**id)));
    }
    for (const std::string& tag : q.tags)
        b.where(
            cat("m.id IN (SELECT mt.motion_id FROM motion_tags mt JOIN tags t ON t.id = mt.tag_id "
                "WHERE t.name = ",
                b.param(tag), ")"));

    std::string sql = cat("SELECT ", summary_columns());
    if (!distance_sql.empty()) sql += cat(", ", distance_sql);
    if (knn) sql += ", g.min_x, g.max_x, g.min_y, g.max_y, g.min_z, g.max_z";
    if (b.has_rtree())
        sql += cat(" FROM motion_goals g CROSS JOIN motions m ON m.id = g.id AND ", b.rtree_sql(),
                   b.and_sql());
    else
        sql += cat(" FROM motions m", b.where_sql());
    if (knn) return sql;
    const QueryField order =
        q.order_by.value_or(q.goal_near ? QueryField::kGoalDistance : QueryField::kId);
    const std::string key =
        order == QueryField::kGoalDistance ? distance_sql : cat("m.", field_info(order).column);
    const std::string dir = q.descending ? " DESC" : "";
    sql += cat(" ORDER BY ", key, dir, ", m.id", dir);
    if (q.limit) sql += cat(" LIMIT ", b.param(*q.limit));
    return sql;
}

// goal_distance_m is a square root; squaring it again may come out a few
// ulps below the squared distance, so the stop test allows this much.
constexpr double kSquareSlack = 1e-12;

struct Nearer {
    bool operator()(const MotionSummary& a, const MotionSummary& b) const {
        if (a.goal_distance_m != b.goal_distance_m) return a.goal_distance_m < b.goal_distance_m;
        return a.id < b.id;
    }
};

// k nearest from rows in R*Tree score order: keep the k nearest exact goals
// seen, stop when the next box's score is above the k-th squared distance
// (no later goal can be nearer). Should the scores ever not come in order,
// every row is read instead, so the answer stays exact.
Result<std::vector<MotionSummary>> nearest(Statement& stmt, const GoalNear& near) {
    const auto k = static_cast<size_t>(*near.k);
    std::vector<MotionSummary> best;  // a max-heap under Nearer: the k-th nearest on top
    double last_score = 0;
    bool ordered = true;
    for (;;) {
        auto row = stmt.step();
        if (!row) return row.error();
        if (!*row) break;
        double box[6];
        for (int i = 0; i < 6; ++i) box[i] = stmt.column_double(box_column() + i);
        const double score = box_distance2(box, near.point_ws);
        if (score < last_score) ordered = false;
        last_score = score;
        if (ordered && best.size() == k) {
            const double kth = best.front().goal_distance_m;
            if (score > kth * kth * (1 + kSquareSlack)) break;
        }
        REACHDB_ASSIGN_OR_RETURN(MotionSummary r, read_summary(stmt, true));
        if (best.size() < k) {
            best.push_back(std::move(r));
            std::push_heap(best.begin(), best.end(), Nearer{});
        } else if (Nearer{}(r, best.front())) {
            std::pop_heap(best.begin(), best.end(), Nearer{});
            best.back() = std::move(r);
            std::push_heap(best.begin(), best.end(), Nearer{});
        }
    }
    stmt.reset();
    std::sort_heap(best.begin(), best.end(), Nearer{});
    return best;
}

}  // namespace

Result<std::vector<MotionSummary>> run_query(Library& library, const Query& q) {
    REACHDB_TRY(q.validate());
    SqlBuilder b;
    auto sql = build_sql(library, q, b);
    if (!sql) return sql.error();
    // Not cached: every query shape is different SQL, and preparing is cheap.
    auto stmt = library.connection().prepare(*sql);
    if (!stmt) return stmt.error();
    b.bind(*stmt);
    std::vector<MotionSummary> rows;
    if (q.goal_near && q.goal_near->k) {
        auto r = nearest(*stmt, *q.goal_near);
        if (!r) return r.error();
        rows = std::move(*r);
    } else {
        REACHDB_TRY(stmt->each_row([&](Statement& s) -> Status {
            REACHDB_ASSIGN_OR_RETURN(MotionSummary r, read_summary(s, q.goal_near.has_value()));
            rows.push_back(std::move(r));
            return {};
        }));
        return rows;
    }
    // The k nearest, then in the order asked (default: by distance).
    if (q.order_by && *q.order_by != QueryField::kGoalDistance) {
        const QueryField f = *q.order_by;
        // NULLs (NaN) first as in SQLite's ascending order; ties by id, so
        // the order is total and std::sort gives the one result. Not
        // std::stable_sort: its temporary buffer (plain operator new) need
        // not meet the 32-byte alignment of a row's Eigen quaternion under
        // AVX, and the moves into it crashed (db_tests "order and limit").
        auto less = [f](const MotionSummary& a, const MotionSummary& b) {
            const double va = a.value(f), vb = b.value(f);
            if (std::isnan(va) != std::isnan(vb)) return std::isnan(va);
            if (va != vb) return va < vb;
            return a.id < b.id;
        };
        std::sort(rows.begin(), rows.end(), less);
    }
    if (q.descending) std::reverse(rows.begin(), rows.end());
    if (q.limit && rows.size() > static_cast<size_t>(*q.limit))
        rows.resize(static_cast<size_t>(*q.limit));
    return rows;
}

}  // namespace reachdb::db
