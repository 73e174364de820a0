#include "db/library_info.hpp"

#include <algorithm>
#include <cmath>

#include "core/text.hpp"
#include "db/motion_columns.hpp"
#include "db/query.hpp"

namespace reachdb::db {

Distribution distribution_of(std::vector<double>& values) {
    Distribution d;
    d.count = static_cast<int64_t>(values.size());
    if (values.empty()) return d;
    std::sort(values.begin(), values.end());
    // Nearest rank: the smallest value with at least p of the values at or below it.
    auto rank = [&](double p) {
        const auto n = static_cast<double>(values.size());
        const auto i = static_cast<size_t>(std::max(1.0, std::ceil(p * n))) - 1;
        return values[std::min(i, values.size() - 1)];
    };
    d.min = values.front();
    d.median = rank(0.5);
    d.p95 = rank(0.95);
    d.max = values.back();
    return d;
}

namespace {

Result<Distribution> column_distribution(Library& lib, std::string_view column) {
    REACHDB_ASSIGN_OR_RETURN(Statement stmt,
                             lib.connection().prepare(cat("SELECT ", column, " FROM motions WHERE ",
                                                          column, " IS NOT NULL")));
    std::vector<double> values;
    REACHDB_TRY(stmt.each_row([&](Statement& s) { values.push_back(s.column_double(0)); }));
    return distribution_of(values);
}

// Motion counts by the values of a text column (source, hand).
Result<std::map<std::string, int64_t>> counts_by(Library& lib, std::string_view column) {
    REACHDB_ASSIGN_OR_RETURN(
        Statement stmt, lib.connection().prepare(
                            cat("SELECT ", column, ", count(*) FROM motions GROUP BY ", column)));
    std::map<std::string, int64_t> counts;
    REACHDB_TRY(stmt.each_row([&](Statement& s) { counts[s.column_text(0)] = s.column_int(1); }));
    return counts;
}

Result<std::vector<LibraryInfo::Named>> named_rows(Library& lib, std::string_view sql) {
    REACHDB_ASSIGN_OR_RETURN(Statement stmt, lib.connection().prepare(sql));
    std::vector<LibraryInfo::Named> out;
    REACHDB_TRY(stmt.each_row([&](Statement& s) {
        out.push_back({s.column_int(0), s.column_text(1), s.column_text(2), s.column_int(3)});
    }));
    return out;
}

}  // namespace

Result<LibraryInfo> library_info(Library& lib) {
    LibraryInfo info;
    info.path = lib.path();
    info.schema_version = lib.schema_version();
    // One read transaction, so every figure describes the same snapshot.
    REACHDB_TRY(lib.connection().exec("BEGIN"));
    struct End {
        Library& lib;
        ~End() { (void)lib.connection().exec("COMMIT"); }
    } end{lib};

    REACHDB_ASSIGN_OR_RETURN(info.count_by_source, counts_by(lib, "source"));
    for (const auto& [source, n] : info.count_by_source) info.motion_count += n;
    REACHDB_ASSIGN_OR_RETURN(info.count_by_hand, counts_by(lib, "hand"));

    const QueryField parameters[] = {
        QueryField::kHeight,     QueryField::kVelocity, QueryField::kDuration, QueryField::kFps,
        QueryField::kFrameCount, QueryField::kGoalX,    QueryField::kGoalY,    QueryField::kGoalZ};
    for (QueryField f : parameters) {
        REACHDB_ASSIGN_OR_RETURN(const Distribution d,
                                 column_distribution(lib, field_info(f).column));
        info.parameters.emplace_back(std::string(field_info(f).name), d);
    }
    for (const MetricColumn& m : kMetricColumns) {
        REACHDB_ASSIGN_OR_RETURN(const Distribution d, column_distribution(lib, m.column));
        info.metrics.emplace_back(std::string(m.query_name), d);
    }

    REACHDB_ASSIGN_OR_RETURN(info.models,
                             named_rows(lib,
                                        "SELECT id, name, file_sha256, (SELECT count(*) FROM "
                                        "motions m WHERE m.model_id = x.id) "
                                        "FROM models x ORDER BY id"));
    REACHDB_ASSIGN_OR_RETURN(
        info.sweeps,
        named_rows(
            lib,
            "SELECT id, name, config, (SELECT count(*) FROM motions m WHERE m.sweep_id = x.id) "
            "FROM sweeps x ORDER BY id"));
    REACHDB_ASSIGN_OR_RETURN(
        info.tags,
        named_rows(
            lib,
            "SELECT id, name, '', (SELECT count(*) FROM motion_tags t WHERE t.tag_id = x.id) "
            "FROM tags x ORDER BY name"));
    REACHDB_ASSIGN_OR_RETURN(
        info.jobs,
        named_rows(
            lib,
            "SELECT id, key, (SELECT count(*) FROM job_items i WHERE i.job_id = x.id) || ' of ' || "
            "item_count || ' items done', 0 FROM jobs x ORDER BY id"));
    return info;
}

}  // namespace reachdb::db
