#include "db/motion_columns.hpp"

#include <vector>

#include "core/text.hpp"
#include "db/query.hpp"

namespace reachdb::db {

namespace {

using Row = MotionSummary;

// A column bound from and read into one member of the summary.
template <auto Member>
constexpr MotionColumn member_column(std::string_view name, ColumnType type) {
    return {name, type, [](Statement& s, int index, const Row& r) { s.bind(index, r.*Member); },
            [](const Statement& s, int col, Row& r) -> Status {
                using T = std::remove_cvref_t<decltype(r.*Member)>;
                if constexpr (std::is_same_v<T, double>)
                    r.*Member = s.column_double(col);
                else if constexpr (std::is_same_v<T, int64_t>)
                    r.*Member = s.column_int(col);
                else if constexpr (std::is_same_v<T, std::string>)
                    r.*Member = s.column_text(col);
                else
                    r.*Member = s.column_optional_int(col);
                return {};
            }};
}

// Goal position (axis 0..2) and rotation (w, x, y, z = 0..3) components.
template <int Axis>
constexpr MotionColumn goal_column(std::string_view name) {
    return {name, ColumnType::kReal,
            [](Statement& s, int index, const Row& r) { s.bind(index, r.goal_ws[Axis]); },
            [](const Statement& s, int col, Row& r) -> Status {
                r.goal_ws[Axis] = s.column_double(col);
                return {};
            }};
}
template <int Part>
double& quat_part(Quat& q) {
    if constexpr (Part == 0) return q.w();
    if constexpr (Part == 1) return q.x();
    if constexpr (Part == 2) return q.y();
    return q.z();
}
template <int Part>
constexpr MotionColumn rotation_column(std::string_view name) {
    return {name, ColumnType::kReal,
            [](Statement& s, int index, const Row& r) {
                Quat q = r.goal_rot;
                s.bind(index, quat_part<Part>(q));
            },
            [](const Statement& s, int col, Row& r) -> Status {
                quat_part<Part>(r.goal_rot) = s.column_double(col);
                return {};
            }};
}

// A text column of an enum: written by its name, read by its one parser;
// unknown text in a stored row is a corrupt library.
template <auto Member, auto kName, auto kParse>
constexpr MotionColumn enum_column(std::string_view name) {
    return {name, ColumnType::kText,
            [](Statement& s, int index, const Row& r) { s.bind(index, kName(r.*Member)); },
            [](const Statement& s, int col, Row& r) -> Status {
                auto value = kParse(s.column_text(col));
                if (!value) return corrupt_error(cat("motion ", r.id, ": ", value.error().message));
                r.*Member = *value;
                return {};
            }};
}

const MotionColumn kParameterColumns[] = {
    enum_column<&Row::source, source_name, parse_source>("source"),
    member_column<&Row::skeleton_id>("skeleton_id", ColumnType::kInteger),
    member_column<&Row::model_id>("model_id", ColumnType::kInteger),
    member_column<&Row::sweep_id>("sweep_id", ColumnType::kInteger),
    member_column<&Row::seed>("seed", ColumnType::kInteger),
    member_column<&Row::height_m>("height_m", ColumnType::kReal),
    member_column<&Row::velocity_mps>("velocity_mps", ColumnType::kReal),
    goal_column<0>("goal_x"),
    goal_column<1>("goal_y"),
    goal_column<2>("goal_z"),
    rotation_column<0>("goal_qw"),
    rotation_column<1>("goal_qx"),
    rotation_column<2>("goal_qy"),
    rotation_column<3>("goal_qz"),
    member_column<&Row::duration_s>("duration_s", ColumnType::kReal),
    member_column<&Row::fps>("fps", ColumnType::kReal),
    member_column<&Row::keyframe_count>("keyframe_count", ColumnType::kInteger),
    member_column<&Row::frame_count>("frame_count", ColumnType::kInteger),
    member_column<&Row::created_at>("created_at", ColumnType::kText),
    member_column<&Row::gen_index>("gen_index", ColumnType::kInteger),
    {"is_validation", ColumnType::kInteger,
     [](Statement& s, int index, const Row& r) {
         if (r.validation)
             s.bind(index, int64_t{*r.validation});
         else
             s.bind_null(index);
     },
     [](const Statement& s, int col, Row& r) -> Status {
         if (auto v = s.column_optional_int(col)) r.validation = *v != 0;
         return {};
     }},
    enum_column<&Row::hand, hand_name, parse_hand>("hand"),
};

std::vector<MotionColumn> all_columns() {
    std::vector<MotionColumn> out(std::begin(kParameterColumns), std::end(kParameterColumns));
    for (const MetricColumn& m : kMetricColumns)
        out.push_back({m.column, ColumnType::kReal, nullptr, nullptr, m.field});
    return out;
}

}  // namespace

std::span<const MotionColumn> motion_columns() {
    static const std::vector<MotionColumn> columns = all_columns();
    return columns;
}

std::string motion_select_list(std::string_view alias) {
    std::string out;
    for (const MotionColumn& c : motion_columns())
        out += cat(out.empty() ? "" : ", ", alias, alias.empty() ? "" : ".", c.name);
    return out;
}

const std::string& motion_insert_sql() {
    static const std::string sql = [] {
        std::string values;
        for (size_t i = 1; i <= motion_columns().size(); ++i)
            values += cat(i == 1 ? "?" : ", ?", i);
        return cat("INSERT INTO motions (", motion_select_list(""), ") VALUES (", values, ")");
    }();
    return sql;
}

void bind_motion_columns(Statement& s, const MotionSummary& row) {
    int index = 1;
    for (const MotionColumn& c : motion_columns()) {
        if (c.metric)
            s.bind(index, row.metrics.*c.metric);
        else
            c.bind(s, index, row);
        ++index;
    }
}

Status read_motion_columns(const Statement& s, int first, MotionSummary& row) {
    int col = first;
    for (const MotionColumn& c : motion_columns()) {
        if (c.metric)
            row.metrics.*c.metric = s.column_double(col);
        else
            REACHDB_TRY(c.read(s, col, row));
        ++col;
    }
    return {};
}

std::string added_metric_columns_sql(int version) {
    std::string sql;
    for (const MetricColumn& m : kMetricColumns)
        if (m.since_version == version)
            sql += cat("ALTER TABLE motions ADD COLUMN ", m.column, " REAL;\n");
    return sql;
}

}  // namespace reachdb::db
