// Readers query while a writer writes (WAL); a second writer waits for the
// first, then proceeds, or fails with a clear message when its wait is over.
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

#include "db/motion_store.hpp"
#include "db/query.hpp"
#include "tests/db/synthetic_motion.hpp"
#include "tests/db/temp_dir.hpp"

using namespace reachdb;
using namespace reachdb::db;
using reachdb::testing::TempDir;

namespace {

constexpr size_t kBatch = 20;

std::vector<MotionRecord> batch_of(std::mt19937_64& rng) {
    std::vector<MotionRecord> records(kBatch);
    for (auto& r : records) r.motion = reachdb::testing::random_motion(rng, 10);
    return records;
}

}  // namespace

TEST_CASE("a reader sees whole batches while a writer writes", "[db][concurrency]") {
    TempDir dir;
    const auto path = dir / "library.db";
    { REQUIRE(Library::open(path, {.access = Access::kCreate}).ok()); }

    std::atomic<bool> done{false};
    std::atomic<int> write_failures{0};
    std::thread writer([&] {
        auto lib = Library::open(path);
        if (!lib) {
            ++write_failures;
            done = true;
            return;
        }
        std::mt19937_64 rng(1);
        for (int b = 0; b < 30; ++b)
            if (!insert_motions(*lib, batch_of(rng)).ok()) ++write_failures;
        done = true;
    });

    auto reader = Library::open(path, {.access = Access::kReadOnly});
    REQUIRE(reader.ok());
    int reads = 0;
    int64_t last = 0;
    bool consistent = true, monotonic = true;
    while (!done || reads < 5) {
        // One read transaction: the motion rows, frames and R*Tree agree.
        REQUIRE(reader->connection().exec("BEGIN").ok());
        const int64_t motions = *reader->connection().query_int("SELECT count(*) FROM motions");
        const int64_t frames =
            *reader->connection().query_int("SELECT count(*) FROM motion_frames");
        Query q;
        q.goal_near = GoalNear{Vec3(0, 1.2, 0.4), std::nullopt, 3};
        auto near = run_query(*reader, q);
        const int64_t goals = *reader->connection().query_int("SELECT count(*) FROM motion_goals");
        REQUIRE(reader->connection().exec("COMMIT").ok());
        REQUIRE(near.ok());
        consistent = consistent && motions == frames && motions == goals && motions % kBatch == 0 &&
                     near->size() == static_cast<size_t>(std::min<int64_t>(motions, 3));
        monotonic = monotonic && motions >= last;
        last = motions;
        ++reads;
    }
    writer.join();
    CHECK(write_failures == 0);
    CHECK(consistent);
    CHECK(monotonic);
    CHECK(*reader->connection().query_int("SELECT count(*) FROM motions") == 30 * kBatch);
}

TEST_CASE("a second writer waits, then proceeds or fails clearly", "[db][concurrency]") {
    TempDir dir;
    const auto path = dir / "library.db";
    auto first = Library::open(path, {.access = Access::kCreate});
    REQUIRE(first.ok());
    std::mt19937_64 rng(2);

    SECTION("fails clearly when the wait runs out") {
        auto second = Library::open(path, {.busy_timeout_ms = 50});
        REQUIRE(second.ok());
        auto txn = WriteTransaction::begin(*first);
        REQUIRE(txn.ok());
        auto r = insert_motions(*second, batch_of(rng));
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message,
                   Catch::Contains("database is locked") && Catch::Contains("write lock"));
        txn->rollback();
        REQUIRE(insert_motions(*second, batch_of(rng)).ok());
        CHECK(*motion_count(*second) == kBatch);
    }
    SECTION("proceeds once the first commits") {
        auto txn = WriteTransaction::begin(*first);
        REQUIRE(txn.ok());
        REQUIRE(insert_motion(*first, batch_of(rng)[0], utc_timestamp()).ok());
        std::atomic<bool> second_ok{false};
        // A wait far longer than the first writer needs to commit.
        std::thread second([&] {
            auto lib = Library::open(path, {.busy_timeout_ms = 60000});
            std::mt19937_64 r2(3);
            second_ok = lib.ok() && insert_motions(*lib, batch_of(r2)).ok();
        });
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        REQUIRE(txn->commit().ok());
        second.join();
        CHECK(second_ok);
        CHECK(*motion_count(*first) == 1 + kBatch);
    }
}
