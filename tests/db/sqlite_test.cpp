#include "db/sqlite.hpp"

#include <catch2/catch.hpp>
#include <random>
#include <string>

#include "core/text.hpp"
#include "db/job.hpp"
#include "db/library.hpp"
#include "db/motion_store.hpp"
#include "tests/db/synthetic_motion.hpp"
#include "tests/db/temp_dir.hpp"

using namespace reachdb;
using namespace reachdb::db;
using reachdb::testing::TempDir;
using reachdb::testing::write_bytes;

namespace {

Connection open_scratch(const TempDir& dir) {
    auto c = Connection::open((dir / "s.db").string(), Connection::Mode::kReadWriteCreate);
    REQUIRE(c.ok());
    REQUIRE(c->exec("CREATE TABLE t (a INTEGER, b TEXT)").ok());
    return std::move(*c);
}

int64_t rows(Connection& c) { return *c.query_int("SELECT count(*) FROM t"); }

}  // namespace

TEST_CASE("a bind to a parameter the statement lacks fails its step", "[db][sqlite]") {
    TempDir dir;
    Connection c = open_scratch(dir);
    auto s = c.prepare("INSERT INTO t (a, b) VALUES (?1, ?2)");
    REQUIRE(s.ok());
    s->bind(1, int64_t{7});
    s->bind(3, "no such parameter");  // SQLITE_RANGE
    s->bind(2, "kept");
    auto r = s->run();
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().kind == ErrorKind::kInvalidInput);
    CHECK_THAT(r.error().message, Catch::Contains("cannot bind parameter 3") &&
                                      Catch::Contains("column index out of range") &&
                                      Catch::Contains("INSERT INTO t"));
    CHECK(rows(c) == 0);  // the statement did not run
    // After the reset the statement binds and runs again.
    s->bind(1, int64_t{8});
    s->bind(2, "fine");
    REQUIRE(s->run().ok());
    CHECK(rows(c) == 1);
}

TEST_CASE("a value above SQLite's length limit fails its step", "[db][sqlite]") {
    TempDir dir;
    Connection c = open_scratch(dir);
    constexpr int kLimitBytes = 100;
    sqlite3_limit(c.handle(), SQLITE_LIMIT_LENGTH, kLimitBytes);
    auto s = c.prepare("INSERT INTO t (a, b) VALUES (?1, ?2)");
    REQUIRE(s.ok());
    s->bind(1, int64_t{1});
    s->bind(2, std::string(kLimitBytes + 1, 'x'));  // SQLITE_TOOBIG
    auto r = s->run();
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("cannot bind parameter 2") &&
                                      Catch::Contains("string or blob too big"));
    CHECK(rows(c) == 0);
    const std::vector<uint8_t> blob(kLimitBytes + 1, 0);
    s->bind(1, int64_t{2});
    s->bind_blob_static(2, blob);
    CHECK_FALSE(s->run().ok());
    CHECK(rows(c) == 0);
}

TEST_CASE("a write while another connection holds the write lock is busy", "[db][sqlite]") {
    TempDir dir;
    auto a = Library::open(dir / "busy.db", {.access = Access::kCreate});
    REQUIRE(a.ok());
    auto b = Library::open(dir / "busy.db", {.busy_timeout_ms = 0});
    REQUIRE(b.ok());
    auto held = WriteTransaction::begin(*a);
    REQUIRE(held.ok());
    auto s = b->connection().prepare("INSERT INTO tags (name) VALUES ('x')");
    REQUIRE(s.ok());
    auto r = s->run();
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().kind == ErrorKind::kBusy);
    CHECK_THAT(r.error().message, Catch::Contains("another writer holds the library"));
    auto txn = WriteTransaction::begin(*b);
    REQUIRE_FALSE(txn.ok());
    CHECK(txn.error().kind == ErrorKind::kBusy);
    REQUIRE(held->commit().ok());
    CHECK(s->run().ok());
}

TEST_CASE("opening says what is wrong with a file by the error's kind", "[db][sqlite]") {
    TempDir dir;
    auto missing = Library::open(dir / "missing.db");
    REQUIRE_FALSE(missing.ok());
    CHECK(missing.error().kind == ErrorKind::kIo);
    write_bytes(dir / "text.db", std::string(5000, 'x'));
    auto text = Library::open(dir / "text.db");
    REQUIRE_FALSE(text.ok());
    CHECK(text.error().kind == ErrorKind::kCorrupt);
    CHECK_THAT(text.error().message, Catch::Contains("is not a reachdb library"));
    {
        auto lib = Library::open(dir / "new.db", {.access = Access::kCreate});
        REQUIRE(lib.ok());
        REQUIRE(lib->connection().exec("PRAGMA user_version = 99").ok());
    }
    auto newer = Library::open(dir / "new.db");
    REQUIRE_FALSE(newer.ok());
    CHECK(newer.error().kind == ErrorKind::kUnsupported);
}

TEST_CASE("a job item another run already wrote is busy, not a bad input", "[db][sqlite][job]") {
    TempDir dir;
    auto first = Library::open(dir / "job.db", {.access = Access::kCreate});
    REQUIRE(first.ok());
    auto second = Library::open(dir / "job.db");
    REQUIRE(second.ok());
    auto job1 = open_job(*first, "generate x", 10);
    REQUIRE(job1.ok());
    auto job2 = open_job(*second, "generate x", 10);
    REQUIRE(job2.ok());
    CHECK(job2->id == job1->id);
    // Both runs found item 4 remaining; the first commits it, the second then fails.
    const std::vector<int64_t> items = {4};
    REQUIRE(insert_motions(*first, {}, {&*job1, items}).ok());
    auto late = insert_motions(*second, {}, {&*job2, items});
    REQUIRE_FALSE(late.ok());
    CHECK(late.error().kind == ErrorKind::kBusy);
    CHECK_THAT(late.error().message, Catch::Contains("another run of this job is writing"));
}

TEST_CASE("source and hand text other than the known names is refused", "[db][sqlite]") {
    CHECK(*parse_source("ground-truth") == MotionSource::kGroundTruth);
    CHECK(*parse_source("imported") == MotionSource::kImported);
    CHECK(*parse_hand("left") == Hand::kLeft);
    auto source = parse_source("mocap");
    REQUIRE_FALSE(source.ok());
    CHECK(source.error().message ==
          "motion source 'mocap' is unknown: valid are ground-truth, network, imported, knn, "
          "rbf, barycentric");
    auto hand = parse_hand("both");
    REQUIRE_FALSE(hand.ok());
    CHECK(hand.error().message == "hand 'both' is unknown: valid are right, left");

    // A stored row with an unknown hand (past the CHECK) reads back as corrupt.
    TempDir dir;
    auto lib = Library::open(dir / "hand.db", {.access = Access::kCreate});
    REQUIRE(lib.ok());
    std::mt19937_64 rng(12);
    MotionRecord r;
    r.motion = reachdb::testing::random_motion(rng, 2);
    auto ids = insert_motions(*lib, std::span<const MotionRecord>(&r, 1));
    REQUIRE(ids.ok());
    REQUIRE(lib->connection()
                .exec("PRAGMA ignore_check_constraints = ON; UPDATE motions SET hand = 'up'")
                .ok());
    auto m = read_motion(*lib, (*ids)[0]);
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().kind == ErrorKind::kCorrupt);
    CHECK_THAT(m.error().message, Catch::Contains("hand 'up' is unknown: valid are right, left"));
}
