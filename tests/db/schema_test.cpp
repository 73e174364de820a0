#include "db/schema.hpp"

#include <catch2/catch.hpp>
#include <map>

#include "core/text.hpp"
#include "db/library.hpp"
#include "db/library_check.hpp"
#include "db/motion_columns.hpp"
#include "db/motion_store.hpp"
#include "tests/db/synthetic_motion.hpp"
#include "tests/db/temp_dir.hpp"

using namespace reachdb;
using namespace reachdb::db;
using reachdb::testing::read_bytes;
using reachdb::testing::TempDir;
using reachdb::testing::write_bytes;

namespace {

int64_t pragma(Library& lib, const char* sql) { return *lib.connection().query_int(sql); }

double pragma_double(Library& lib, const char* sql) {
    auto s = lib.connection().prepare(sql);
    REQUIRE(s.ok());
    REQUIRE(*s->step());
    return s->column_double(0);
}

std::string pragma_text(Library& lib, const char* sql) {
    auto s = lib.connection().prepare(sql);
    REQUIRE(s.ok());
    REQUIRE(*s->step());
    return s->column_text(0);
}

// A plain SQLite file made by the sqlite3 API, not by reachdb.
void make_plain_sqlite(const std::filesystem::path& path, const std::string& sql) {
    auto c = Connection::open(path.string(), Connection::Mode::kReadWriteCreate);
    REQUIRE(c.ok());
    REQUIRE(c->exec(sql).ok());
}

// A library built from tests/db/fixtures/library_v<version>.sql: refused
// read-only (it must be migrated first), then migrated by a writing open.
Result<Library> open_fixture(const TempDir& dir, int version) {
    const auto path = dir / cat("v", version, ".db");
    make_plain_sqlite(path, read_bytes(cat(REACHDB_TEST_FIXTURES "/library_v", version, ".sql")));
    auto ro = Library::open(path, {.access = Access::kReadOnly});
    REQUIRE_FALSE(ro.ok());
    CHECK_THAT(ro.error().message,
               Catch::Contains(cat("schema version ", version, ", older than ", kSchemaVersion)));
    auto lib = Library::open(path);
    REQUIRE(lib.ok());
    return lib;
}

}  // namespace

TEST_CASE("a new library is stamped and set up", "[db][schema]") {
    TempDir dir;
    auto lib = Library::open(dir / "library.db", {.access = Access::kCreate});
    REQUIRE(lib.ok());
    CHECK(lib->schema_version() == kSchemaVersion);
    CHECK(pragma(*lib, "PRAGMA application_id") == kApplicationId);
    CHECK(pragma(*lib, "PRAGMA user_version") == kSchemaVersion);
    CHECK(pragma_text(*lib, "PRAGMA journal_mode") == "wal");
    CHECK(pragma(*lib, "PRAGMA synchronous") == 2);  // FULL
    CHECK(pragma(*lib, "PRAGMA foreign_keys") == 1);
    for (const char* table :
         {"skeletons", "models", "sweeps", "motions", "motion_frames", "tags", "motion_tags",
          "motion_goals", "jobs", "job_items", "imported_files"}) {
        INFO(table);
        auto s = lib->connection().prepare("SELECT count(*) FROM sqlite_schema WHERE name = ?1");
        REQUIRE(s.ok());
        s->bind(1, table);
        REQUIRE(*s->step());
        CHECK(s->column_int(0) == 1);
    }
}

TEST_CASE("reopening keeps the library; NORMAL durability is an option", "[db][schema]") {
    TempDir dir;
    { REQUIRE(Library::open(dir / "a.db", {.access = Access::kCreate}).ok()); }
    auto lib = Library::open(dir / "a.db", {.durability = Durability::kNormal});
    REQUIRE(lib.ok());
    CHECK(pragma(*lib, "PRAGMA synchronous") == 1);
    auto ro = Library::open(dir / "a.db", {.access = Access::kReadOnly});
    REQUIRE(ro.ok());
    CHECK(ro->read_only());
    CHECK_FALSE(WriteTransaction::begin(*ro).ok());
}

TEST_CASE("a reader keeps to queries and leaves nothing beside the library", "[db][schema]") {
    TempDir dir;
    const auto path = dir / "a.db";
    { REQUIRE(Library::open(path, {.access = Access::kCreate}).ok()); }
    CHECK_FALSE(std::filesystem::exists(dir / "a.db-wal"));
    const std::string before = read_bytes(path);
    {
        auto ro = Library::open(path, {.access = Access::kReadOnly});
        REQUIRE(ro.ok());
        CHECK(pragma(*ro, "PRAGMA query_only") == 1);
        CHECK(pragma(*ro, "SELECT count(*) FROM motions") == 0);
        CHECK_FALSE(ro->connection().exec("CREATE TABLE t (x)").ok());
        CHECK(std::filesystem::exists(dir / "a.db-shm"));  // open: SQLite's WAL index
    }
    CHECK_FALSE(std::filesystem::exists(dir / "a.db-wal"));
    CHECK_FALSE(std::filesystem::exists(dir / "a.db-shm"));
    CHECK(read_bytes(path) == before);
}

TEST_CASE("opening what is not a reachdb library fails and changes nothing", "[db][schema]") {
    TempDir dir;
    SECTION("missing file without create") {
        auto r = Library::open(dir / "missing.db");
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("does not exist"));
        CHECK_FALSE(std::filesystem::exists(dir / "missing.db"));
    }
    SECTION("another application's SQLite file") {
        make_plain_sqlite(
            dir / "other.db",
            "CREATE TABLE t (x); INSERT INTO t VALUES (1); PRAGMA application_id = 42;");
        const std::string before = read_bytes(dir / "other.db");
        for (Access a : {Access::kReadOnly, Access::kReadWrite, Access::kCreate}) {
            auto r = Library::open(dir / "other.db", {.access = a});
            REQUIRE_FALSE(r.ok());
            CHECK_THAT(r.error().message,
                       Catch::Contains("is not a reachdb library") && Catch::Contains("42"));
        }
        CHECK(read_bytes(dir / "other.db") == before);
        CHECK_FALSE(std::filesystem::exists(dir / "other.db-wal"));
    }
    SECTION("a plain SQLite file without an application id") {
        make_plain_sqlite(dir / "plain.db", "CREATE TABLE t (x);");
        const std::string before = read_bytes(dir / "plain.db");
        auto r = Library::open(dir / "plain.db", {.access = Access::kCreate});
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("is not a reachdb library"));
        CHECK(read_bytes(dir / "plain.db") == before);
    }
    SECTION("a text file") {
        write_bytes(dir / "notes.db", std::string(5000, 'x'));
        auto r = Library::open(dir / "notes.db", {.access = Access::kCreate});
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("is not a reachdb library") &&
                                          Catch::Contains("file is not a database"));
        CHECK(read_bytes(dir / "notes.db") == std::string(5000, 'x'));
    }
    SECTION("a directory") {
        auto r = Library::open(dir.path(), {.access = Access::kCreate});
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("is a directory"));
    }
}

TEST_CASE("a library of a newer schema is refused untouched", "[db][schema]") {
    TempDir dir;
    { REQUIRE(Library::open(dir / "new.db", {.access = Access::kCreate}).ok()); }
    {
        auto c = Connection::open((dir / "new.db").string(), Connection::Mode::kReadWrite);
        REQUIRE(c.ok());
        REQUIRE(c->exec("PRAGMA user_version = 99; PRAGMA wal_checkpoint(TRUNCATE)").ok());
    }
    const std::string before = read_bytes(dir / "new.db");
    for (Access a : {Access::kReadOnly, Access::kReadWrite, Access::kCreate}) {
        auto r = Library::open(dir / "new.db", {.access = a});
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message,
                   Catch::Contains(cat("schema version 99, newer than this reachdb supports (",
                                       kSchemaVersion, ")")));
    }
    CHECK(read_bytes(dir / "new.db") == before);
}

TEST_CASE("the version 1 fixture migrates and keeps its motion", "[db][schema][migration]") {
    TempDir dir;
    auto lib = open_fixture(dir, 1);
    CHECK(lib->schema_version() == kSchemaVersion);
    CHECK(pragma(*lib, "PRAGMA user_version") == kSchemaVersion);
    CHECK(pragma(*lib, "SELECT count(*) FROM jobs") == 0);
    // Version 3 rebuilt the goal R*Tree with the exact goal columns.
    CHECK(pragma_text(*lib, "SELECT x || ',' || y || ',' || z FROM motion_goals WHERE id = 7") ==
          "0.4,1.2,0.5");
    auto m = read_motion(*lib, 7);
    REQUIRE(m.ok());
    CHECK(m->record.seed == 42);
    CHECK(m->record.sweep_id == 1);
    CHECK(m->record.motion.params.goal_ws.isApprox(Vec3(0.4, 1.2, 0.5)));
    CHECK(m->record.motion.keyframes.size() == 11);
    CHECK(m->record.motion.frames.size() == 3);
    CHECK(m->record.motion.metrics.hand_position_error_m == 0.004);
    CHECK(std::isnan(m->record.motion.metrics.jerk_mps3));
    // Version 4: generated-motion index and split, unknown for older rows.
    CHECK_FALSE(m->record.gen_index.has_value());
    CHECK_FALSE(m->record.validation.has_value());
    CHECK(pragma(*lib, "SELECT count(*) FROM job_rejections") == 0);
    // Version 5: older motions are right-hand reaches with no residuals before post-processing.
    CHECK(m->record.motion.hand == Hand::kRight);
    CHECK(std::isnan(m->record.motion.metrics.uncorrected_hand_position_error_m));
    CHECK(std::isnan(m->record.motion.metrics.uncorrected_hand_rotation_error_rad));
    CHECK(std::isnan(m->record.motion.metrics.uncorrected_foot_slide_m));
}

TEST_CASE("a version 4 library migrates to the current version and keeps its rows",
          "[db][schema][migration]") {
    TempDir dir;
    auto lib = open_fixture(dir, 4);
    CHECK(pragma(*lib, "PRAGMA user_version") == kSchemaVersion);
    auto m = read_motion(*lib, 8);
    REQUIRE(m.ok());
    // Version 6: speed_mps is now velocity_mps, with its values and its index.
    CHECK(m->record.motion.params.velocity_mps ==
          pragma_double(*lib, "SELECT velocity_mps FROM motions WHERE id = 7"));
    CHECK(pragma(*lib,
                 "SELECT count(*) FROM pragma_table_info('motions') WHERE name = "
                 "'speed_mps'") == 0);
    CHECK(pragma(*lib, "SELECT count(*) FROM sqlite_schema WHERE name = 'motions_velocity'") == 1);
    CHECK(pragma(*lib, "SELECT count(*) FROM sqlite_schema WHERE name = 'motions_speed'") == 0);
    CHECK(m->record.gen_index == 3);
    CHECK(m->record.validation == true);
    CHECK(m->record.motion.params.goal_ws.isApprox(Vec3(-0.3, 1.1, 0.45)));
    CHECK(m->record.motion.metrics.jerk_mps3 == 12.5);
    CHECK(m->record.motion.hand == Hand::kRight);
    CHECK(std::isnan(m->record.motion.metrics.uncorrected_foot_slide_m));
    CHECK(pragma(*lib, "SELECT count FROM job_rejections WHERE reason = 'unreachable'") == 2);
    CHECK(pragma(*lib, "SELECT count(*) FROM motion_goals") == 2);
    // The new columns take values, and the hand column only right or left.
    REQUIRE(
        lib->connection()
            .exec("UPDATE motions SET hand = 'left', uncorrected_foot_slide_m = 0.02 WHERE id = 8")
            .ok());
    m = read_motion(*lib, 8);
    REQUIRE(m.ok());
    CHECK(m->record.motion.hand == Hand::kLeft);
    CHECK(m->record.motion.metrics.uncorrected_foot_slide_m == 0.02);
    auto bad = lib->connection().exec("UPDATE motions SET hand = 'both' WHERE id = 8");
    REQUIRE_FALSE(bad.ok());
    CHECK_THAT(bad.error().message, Catch::Contains("CHECK constraint failed"));
    // Version 5 inserts goals from the store, not by trigger: a new motion lands in the R*Tree.
    CHECK(pragma(*lib, "SELECT count(*) FROM sqlite_schema WHERE name = 'motions_goal_insert'") ==
          0);
    std::mt19937_64 rng(5);
    MotionRecord r;
    r.motion = reachdb::testing::random_motion(rng, 2);
    auto ids = insert_motions(*lib, std::span<const MotionRecord>(&r, 1));
    REQUIRE(ids.ok());
    CHECK(pragma(*lib, "SELECT count(*) FROM motion_goals") == 3);
    auto report = check_library(*lib);
    REQUIRE(report.ok());
    CHECK(report->ok());
}

TEST_CASE("version 8 rebuilds motions with the blending sources and keeps what refers to them",
          "[db][schema][migration]") {
    TempDir dir;
    auto lib = open_fixture(dir, 4);
    // The frames of both motions survived the rebuild (foreign keys were off
    // while the old table was dropped), and still follow their motion.
    CHECK(pragma(*lib, "SELECT count(*) FROM motion_frames") == 2);
    CHECK(pragma(*lib, "SELECT count(*) FROM pragma_foreign_key_check") == 0);
    CHECK(pragma(*lib, "PRAGMA foreign_keys") == 1);
    // Indexes and triggers are back on the new table.
    for (const char* name : {"motions_height", "motions_velocity", "motions_sweep", "motions_model",
                             "motions_sweep_index", "motions_goal_delete", "motions_goal_update"})
        CHECK(pragma(*lib, cat("SELECT count(*) FROM sqlite_schema WHERE name = '", name,
                               "' AND tbl_name = 'motions'")
                               .c_str()) == 1);
    CHECK(pragma(*lib, "SELECT count(*) FROM sqlite_schema WHERE name = 'motions_v8'") == 0);
    // A blending method is a source now; other text is still refused.
    REQUIRE(lib->connection().exec("UPDATE motions SET source = 'rbf' WHERE id = 8").ok());
    auto m = read_motion(*lib, 8);
    REQUIRE(m.ok());
    CHECK(m->record.motion.source == MotionSource::kRbf);
    auto bad = lib->connection().exec("UPDATE motions SET source = 'mocap' WHERE id = 8");
    REQUIRE_FALSE(bad.ok());
    CHECK_THAT(bad.error().message, Catch::Contains("CHECK constraint failed"));
    // Deleting a motion cascades to its frames and its goal, as before.
    REQUIRE(lib->connection().exec("DELETE FROM motions WHERE id = 8").ok());
    CHECK(pragma(*lib, "SELECT count(*) FROM motion_frames") == 1);
    CHECK(pragma(*lib, "SELECT count(*) FROM motion_goals WHERE id = 8") == 0);
}

TEST_CASE("a failing migration rolls back to the version before", "[db][schema][migration]") {
    TempDir dir;
    auto c = Connection::open((dir / "m.db").string(), Connection::Mode::kReadWriteCreate);
    REQUIRE(c.ok());
    const auto real = schema_migrations();
    REQUIRE(migrate(*c, real.first(1), 1).ok());
    CHECK(*c->query_int("PRAGMA user_version") == 1);

    const Migration broken[] = {
        real[0], {2, "CREATE TABLE jobs (id INTEGER PRIMARY KEY); CREATE TABLEX oops;"}};
    auto s = migrate(*c, broken, 2);
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.error().message,
               Catch::Contains("migration to schema version 2 failed, library unchanged"));
    CHECK(*c->query_int("PRAGMA user_version") == 1);
    CHECK(*c->query_int("SELECT count(*) FROM sqlite_schema WHERE name = 'jobs'") == 0);
    CHECK_FALSE(c->in_transaction());

    // The real migration then applies cleanly.
    REQUIRE(migrate(*c, real, 2).ok());
    CHECK(*c->query_int("PRAGMA user_version") == 2);
}

TEST_CASE("the motions column table is the schema's motions table", "[db][schema]") {
    TempDir dir;
    auto lib = Library::open(dir / "columns.db", {.access = Access::kCreate});
    REQUIRE(lib.ok());
    // PRAGMA table_info: every column but id, with the declared type, in any order.
    std::map<std::string, std::string> schema;
    auto info = lib->connection().prepare("SELECT name, type FROM pragma_table_info('motions')");
    REQUIRE(info.ok());
    REQUIRE(
        info->each_row([&](Statement& s) { schema[s.column_text(0)] = s.column_text(1); }).ok());
    REQUIRE(schema.erase("id") == 1);
    std::map<std::string, std::string> table;
    for (const MotionColumn& c : motion_columns())
        table[std::string(c.name)] = c.type == ColumnType::kInteger ? "INTEGER"
                                     : c.type == ColumnType::kReal  ? "REAL"
                                                                    : "TEXT";
    CHECK(table == schema);
    CHECK(motion_columns().size() == schema.size());
    // The derived INSERT prepares against it and names every column once.
    auto insert = lib->connection().prepare(motion_insert_sql());
    REQUIRE(insert.ok());
    CHECK(sqlite3_bind_parameter_count(insert->handle()) ==
          static_cast<int>(motion_columns().size()));
    // A metric of a later version is one derived ALTER.
    CHECK(added_metric_columns_sql(kSchemaVersion + 1).empty());
    CHECK(added_metric_columns_sql(5) ==
          "ALTER TABLE motions ADD COLUMN uncorrected_hand_position_error_m REAL;\n"
          "ALTER TABLE motions ADD COLUMN uncorrected_hand_rotation_error_rad REAL;\n"
          "ALTER TABLE motions ADD COLUMN uncorrected_foot_slide_m REAL;\n");
}
