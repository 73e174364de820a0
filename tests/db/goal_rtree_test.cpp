#include "db/goal_rtree.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <random>
#include <string>
#include <vector>

#include "core/text.hpp"
#include "db/library_check.hpp"
#include "db/motion_store.hpp"
#include "db/query.hpp"
#include "tests/db/synthetic_motion.hpp"
#include "tests/db/temp_dir.hpp"
#include "tests/support/skip.hpp"

using namespace reachdb;
using namespace reachdb::db;
using reachdb::testing::TempDir;

namespace {

Library open_library(const std::filesystem::path& path, bool bulk_goal_insert = false) {
    auto lib =
        Library::open(path, {.access = Access::kCreate, .bulk_goal_insert = bulk_goal_insert});
    REQUIRE(lib.ok());
    return std::move(*lib);
}

std::string rtreecheck(Library& lib, const std::string& table) {
    auto s = lib.connection().prepare(cat("SELECT rtreecheck('", table, "')"));
    REQUIRE(s.ok());
    auto row = s->step();
    REQUIRE(row.ok());
    REQUIRE(*row);
    return s->column_text(0);
}

int64_t count(Library& lib, const std::string& sql) {
    auto n = lib.connection().query_int(sql);
    REQUIRE(n.ok());
    return *n;
}

// The ids a box query finds through the R*Tree of `table`, sorted.
std::vector<int64_t> ids_in_box(Library& lib, const std::string& table, const Vec3& lo,
                                const Vec3& hi) {
    auto s = lib.connection().prepare(
        cat("SELECT id FROM ", table,
            " WHERE max_x >= ?1 AND min_x <= ?2 AND max_y >= ?3 AND min_y <= ?4 "
            "AND max_z >= ?5 AND min_z <= ?6 ORDER BY id"));
    REQUIRE(s.ok());
    for (int a = 0; a < 3; ++a) {
        s->bind(1 + 2 * a, lo[a]);
        s->bind(2 + 2 * a, hi[a]);
    }
    std::vector<int64_t> ids;
    REQUIRE(s->each_row([&](Statement& r) { ids.push_back(r.column_int(0)); }).ok());
    return ids;
}

// A second R*Tree of the same shape that SQLite fills itself, row by row.
void create_reference(Library& lib) {
    REQUIRE(lib.connection()
                .exec("CREATE VIRTUAL TABLE ref_goals USING rtree(id, min_x, max_x, min_y, max_y, "
                      "min_z, max_z, +x, +y, +z)")
                .ok());
}
void insert_reference(Library& lib, const std::vector<GoalEntry>& goals) {
    for (const GoalEntry& g : goals) {
        auto s =
            lib.cached("INSERT INTO ref_goals VALUES (?1, ?2, ?2, ?3, ?3, ?4, ?4, ?2, ?3, ?4)");
        REQUIRE(s.ok());
        (*s)->bind(1, g.motion_id);
        for (int a = 0; a < 3; ++a) (*s)->bind(2 + a, g.goal_ws[a]);
        REQUIRE((*s)->run().ok());
    }
}

std::vector<GoalEntry> random_goals(std::mt19937_64& rng, int64_t first_id, int n) {
    std::vector<GoalEntry> goals;
    for (int i = 0; i < n; ++i) goals.push_back({first_id + i, reachdb::testing::random_goal(rng)});
    return goals;
}

// Every row of both trees: same ids, same float32 boxes, same exact goals.
void require_same_rows(Library& lib) {
    const int64_t n = count(lib, "SELECT count(*) FROM ref_goals");
    CHECK(count(lib, "SELECT count(*) FROM motion_goals") == n);
    CHECK(count(lib,
                "SELECT count(*) FROM motion_goals g JOIN ref_goals r ON r.id = g.id "
                "WHERE g.min_x = r.min_x AND g.max_x = r.max_x AND g.min_y = r.min_y AND "
                "g.max_y = r.max_y AND g.min_z = r.min_z AND g.max_z = r.max_z AND "
                "g.x = r.x AND g.y = r.y AND g.z = r.z") == n);
}

}  // namespace

TEST_CASE("batched goal inserts build the R*Tree SQLite would accept as its own",
          "[db][goal_rtree]") {
    if (!goal_rtree_batch_supported())
        REACHDB_SKIP("SQLite " << sqlite3_libversion()
                               << "'s R*Tree caches nodes across statements: no bulk insert");
    TempDir dir;
    Library lib = open_library(dir / "goals.db");
    create_reference(lib);
    std::mt19937_64 rng(311);
    int64_t next_id = 1;
    // Batches from one goal (the root as a leaf) to more than a root node
    // holds, so the tree grows to three levels and splits at every level.
    for (int n : {1, 3, 50, 700, 2000, 2500, 900}) {
        const auto goals = random_goals(rng, next_id, n);
        next_id += n;
        auto txn = WriteTransaction::begin(lib);
        REQUIRE(txn.ok());
        REQUIRE(insert_goals(lib, goals).ok());
        insert_reference(lib, goals);
        REQUIRE(txn->commit().ok());
        INFO("after a batch of " << n);
        REQUIRE(rtreecheck(lib, "motion_goals") == "ok");
    }
    CHECK(count(lib, "SELECT count(*) FROM motion_goals") == next_id - 1);
    // Depth is the root's first two bytes, big-endian.
    CHECK(count(lib,
                "SELECT hex(substr(data, 1, 2)) = '0002' FROM motion_goals_node "
                "WHERE nodeno = 1") == 1);
    require_same_rows(lib);
    for (int i = 0; i < 50; ++i) {
        const Vec3 c = reachdb::testing::random_goal(rng);
        const double half = i % 2 == 0 ? 0.05 : 0.2;
        const Vec3 lo = c.array() - half, hi = c.array() + half;
        INFO("box " << i);
        CHECK(ids_in_box(lib, "motion_goals", lo, hi) == ids_in_box(lib, "ref_goals", lo, hi));
    }
}

TEST_CASE("SQLite's own R*Tree writes mix with batched inserts in one transaction",
          "[db][goal_rtree]") {
    if (!goal_rtree_batch_supported())
        REACHDB_SKIP("SQLite " << sqlite3_libversion()
                               << "'s R*Tree caches nodes across statements: no bulk insert");
    TempDir dir;
    Library lib = open_library(dir / "mixed.db");
    create_reference(lib);
    std::mt19937_64 rng(17);
    auto both = [&](const std::string& sql) {
        REQUIRE(lib.connection().exec(sql).ok());
        std::string ref = sql;
        ref.replace(ref.find("motion_goals"), 12, "ref_goals");
        REQUIRE(lib.connection().exec(ref).ok());
    };
    const auto first = random_goals(rng, 1, 3000);
    {
        auto txn = WriteTransaction::begin(lib);
        REQUIRE(txn.ok());
        REQUIRE(insert_goals(lib, first).ok());
        insert_reference(lib, first);
        REQUIRE(txn->commit().ok());
    }
    auto txn = WriteTransaction::begin(lib);
    REQUIRE(txn.ok());
    // SQLite deletes (condensing underfull nodes), moves and inserts rows in
    // the batched tree, then a batch goes in after them and SQLite inserts again.
    both("DELETE FROM motion_goals WHERE id % 5 = 0");
    both(
        "UPDATE motion_goals SET min_x = max_x + 0.25, max_x = max_x + 0.25, x = x + 0.25 "
        "WHERE id % 7 = 0");
    both("INSERT INTO motion_goals VALUES (5001, 0.1, 0.1, 1.0, 1.0, 0.2, 0.2, 0.1, 1.0, 0.2)");
    const auto second = random_goals(rng, 6000, 1500);
    REQUIRE(insert_goals(lib, second).ok());
    insert_reference(lib, second);
    both("INSERT INTO motion_goals VALUES (5002, -0.3, -0.3, 1.5, 1.5, 0.4, 0.4, -0.3, 1.5, 0.4)");
    both("DELETE FROM motion_goals WHERE id % 13 = 0");
    REQUIRE(rtreecheck(lib, "motion_goals") == "ok");
    REQUIRE(txn->commit().ok());
    REQUIRE(rtreecheck(lib, "motion_goals") == "ok");
    require_same_rows(lib);
    const Vec3 lo(-0.3, 0.8, 0.0), hi(0.3, 1.4, 0.6);
    CHECK(ids_in_box(lib, "motion_goals", lo, hi) == ids_in_box(lib, "ref_goals", lo, hi));
}

TEST_CASE("a bad goal batch is an error and the tree stays as it was", "[db][goal_rtree]") {
    if (!goal_rtree_batch_supported())
        REACHDB_SKIP("SQLite " << sqlite3_libversion()
                               << "'s R*Tree caches nodes across statements: no bulk insert");
    TempDir dir;
    Library lib = open_library(dir / "bad.db");
    std::mt19937_64 rng(5);
    const auto goals = random_goals(rng, 1, 400);
    CHECK_FALSE(insert_goals(lib, goals).ok());  // no transaction
    {
        auto txn = WriteTransaction::begin(lib);
        REQUIRE(insert_goals(lib, goals).ok());
        REQUIRE(txn->commit().ok());
    }
    const std::string before = rtreecheck(lib, "motion_goals");
    for (const auto& bad :
         {std::vector<GoalEntry>{{900, Vec3(0, 1, 0)}, {900, Vec3(0, 1.1, 0)}},  // twice
          std::vector<GoalEntry>{{901, Vec3(0, 1, 0)}, {7, Vec3(0, 1, 0)}},      // already there
          std::vector<GoalEntry>{{902, Vec3(0, NAN, 0)}}}) {
        auto txn = WriteTransaction::begin(lib);
        REQUIRE(txn.ok());
        auto s = insert_goals(lib, bad);
        REQUIRE_FALSE(s.ok());
        CHECK(s.error().message.find("goal of motion") != std::string::npos);
    }
    CHECK(rtreecheck(lib, "motion_goals") == before);
    CHECK(count(lib, "SELECT count(*) FROM motion_goals") == 400);
    CHECK(count(lib, "SELECT count(*) FROM motion_goals WHERE id >= 900") == 0);
}

namespace {

// Three batches of 1,000 motions through insert_motions, then check and
// exact k-nearest answers from the library read back.
void fill_check_and_query(bool bulk_goal_insert) {
    TempDir dir;
    std::mt19937_64 rng(808);
    std::vector<MotionRecord> records(3000);
    for (MotionRecord& r : records) r.motion = reachdb::testing::random_motion(rng, 0);
    std::vector<int64_t> ids;
    {
        Library lib = open_library(dir / "lib.db", bulk_goal_insert);
        for (size_t first = 0; first < records.size(); first += 1000) {
            auto batch = insert_motions(lib, std::span(records).subspan(first, 1000));
            REQUIRE(batch.ok());
            ids.insert(ids.end(), batch->begin(), batch->end());
        }
    }
    auto lib = Library::open(dir / "lib.db", {.access = Access::kReadOnly});
    REQUIRE(lib.ok());
    auto report = check_library(*lib);
    REQUIRE(report.ok());
    CHECK(report->ok());
    for (int trial = 0; trial < 10; ++trial) {
        const Vec3 p = reachdb::testing::random_goal(rng);
        Query q;
        q.goal_near = GoalNear{p, std::nullopt, int64_t{8}};
        std::vector<std::pair<double, int64_t>> all;
        for (size_t i = 0; i < records.size(); ++i)
            all.emplace_back((records[i].motion.params.goal_ws - p).squaredNorm(), ids[i]);
        std::sort(all.begin(), all.end());
        auto rows = run_query(*lib, q);
        REQUIRE(rows.ok());
        REQUIRE(rows->size() == 8);
        for (size_t i = 0; i < 8; ++i) CHECK((*rows)[i].id == all[i].second);
    }
}

}  // namespace

TEST_CASE("a library filled in batches by SQLite's R*Tree checks clean and answers exactly",
          "[db][goal_rtree]") {
    fill_check_and_query(false);
}

TEST_CASE("a library filled by bulk goal inserts checks clean and answers exactly",
          "[db][goal_rtree]") {
    if (!goal_rtree_batch_supported())
        REACHDB_SKIP("SQLite " << sqlite3_libversion()
                               << "'s R*Tree caches nodes across statements: no bulk insert");
    fill_check_and_query(true);
}
