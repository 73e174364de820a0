#pragma once
// The library schema and its migrations. A reachdb library is an SQLite file
// whose header says PRAGMA application_id = kApplicationId; PRAGMA
// user_version is the schema version. Each migration takes the schema from
// to_version - 1 to to_version; all pending ones run in one transaction, so
// a failure leaves the file as it was. Tables are described in docs/database.md.
#include <algorithm>
#include <span>
#include <string_view>

#include "core/result.hpp"
#include "db/motion_columns.hpp"
#include "db/sqlite.hpp"

namespace reachdb::db {

inline constexpr int32_t kApplicationId = 0x72656163;  // "reac"
// The last version whose migration is written out in db/schema.cpp; a metric
// of a later since_version makes its own (ALTER TABLE motions ADD COLUMN).
inline constexpr int kWrittenSchemaVersion = 8;
inline constexpr int kSchemaVersion = [] {
    int v = kWrittenSchemaVersion;
    for (const MetricColumn& m : kMetricColumns) v = std::max(v, m.since_version);
    return v;
}();

struct Migration {
    int to_version;
    std::string_view sql;
};

// The migrations of this build, in order: version 1 is the base schema.
std::span<const Migration> schema_migrations();

// Apply the migrations above the file's user_version up to target_version
// (with the metric columns of versions above kWrittenSchemaVersion),
// in one BEGIN IMMEDIATE transaction that also stamps application_id and
// user_version. The version is re-read inside the transaction, so two
// processes opening an old file at once migrate it once.
Status migrate(Connection& conn, std::span<const Migration> migrations, int target_version);

}  // namespace reachdb::db
