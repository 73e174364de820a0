#include "db/job.hpp"

#include <catch2/catch.hpp>
#include <numeric>

#include "db/motion_store.hpp"
#include "db/query.hpp"
#include "tests/db/synthetic_motion.hpp"
#include "tests/db/temp_dir.hpp"

using namespace reachdb;
using namespace reachdb::db;
using reachdb::testing::TempDir;

namespace {

constexpr int64_t kItems = 50;
constexpr size_t kBatch = 7;
const std::string kKey = "generate --count 50 --seed 17";

// The deterministic work of item i: its motion depends only on the job seed and i.
MotionRecord item_motion(int64_t item) {
    std::mt19937_64 rng(17 * 1000003 + static_cast<uint64_t>(item));
    MotionRecord r;
    r.motion = reachdb::testing::random_motion(rng, 3);
    r.seed = item;
    return r;
}

// Run the job over its remaining items, stopping after max_batches batches.
void run_job(Library& lib, int max_batches) {
    auto job = open_job(lib, kKey, kItems, "test generator");
    REQUIRE(job.ok());
    auto remaining = remaining_items(lib, *job);
    REQUIRE(remaining.ok());
    for (int batches = 0; batches < max_batches; ++batches) {
        const ItemRange run = remaining->take(static_cast<int64_t>(kBatch));
        if (run.empty()) break;
        std::vector<MotionRecord> records;
        std::vector<int64_t> items(static_cast<size_t>(run.size()));
        std::iota(items.begin(), items.end(), run.first);
        for (int64_t i : items) records.push_back(item_motion(i));
        REQUIRE(insert_motions(lib, records, {&*job, items}).ok());
    }
}

// Every row of a library except created_at, which is a wall-clock time.
std::vector<std::string> rows_of(Library& lib) {
    auto s = lib.connection().prepare(
        "SELECT m.id, m.seed, m.height_m, m.velocity_mps, m.goal_x, m.goal_y, m.goal_z, "
        "m.duration_s, "
        "m.jerk_mps3, hex(f.keyframes), hex(f.frames) FROM motions m JOIN motion_frames f ON "
        "f.motion_id = m.id "
        "ORDER BY m.id");
    REQUIRE(s.ok());
    std::vector<std::string> rows;
    while (*s->step()) {
        std::string row;
        for (int c = 0; c < 11; ++c) row += s->column_text(c) + "|";
        rows.push_back(row);
    }
    return rows;
}

}  // namespace

TEST_CASE("an interrupted job resumes to the same rows as an uninterrupted run", "[db][job]") {
    TempDir dir;
    auto whole = Library::open(dir / "whole.db", {.access = Access::kCreate});
    REQUIRE(whole.ok());
    run_job(*whole, 1000);

    auto resumed_path = dir / "resumed.db";
    {
        auto lib = Library::open(resumed_path, {.access = Access::kCreate});
        REQUIRE(lib.ok());
        run_job(*lib, 3);  // stops part-way, as a killed run would
        auto job = open_job(*lib, kKey, kItems);
        REQUIRE(job.ok());
        CHECK(*done_item_count(*lib, *job) == 3 * static_cast<int64_t>(kBatch));
        auto left = remaining_items(*lib, *job);
        REQUIRE(left.ok());
        CHECK(left->count() == kItems - 21);
        CHECK(left->take(kItems).first == 21);
        // A batch that fails mid-way marks nothing done.
        std::vector<MotionRecord> records = {item_motion(21), item_motion(22)};
        records[1].motion.params.velocity_mps = NAN;
        const std::vector<int64_t> items = {21, 22};
        CHECK_FALSE(insert_motions(*lib, records, {&*job, items}).ok());
        CHECK(*done_item_count(*lib, *job) == 21);
    }
    {
        auto lib = Library::open(resumed_path);
        REQUIRE(lib.ok());
        run_job(*lib, 1000);
        auto job = open_job(*lib, kKey, kItems);
        CHECK(remaining_items(*lib, *job)->count() == 0);
        CHECK(rows_of(*lib) == rows_of(*whole));
        CHECK(rows_of(*lib).size() == kItems);
    }
}

TEST_CASE("job keys and items are checked", "[db][job]") {
    TempDir dir;
    auto lib = Library::open(dir / "j.db", {.access = Access::kCreate});
    REQUIRE(lib.ok());
    auto job = open_job(*lib, "sweep a", 10);
    REQUIRE(job.ok());
    CHECK_THAT(open_job(*lib, "sweep a", 11).error().message,
               Catch::Contains("was started with 10 items, not 11"));
    CHECK_FALSE(open_job(*lib, "", 1).ok());
    const std::vector<int64_t> out_of_range = {10};
    CHECK_THAT(insert_motions(*lib, {}, {&*job, out_of_range}).error().message,
               Catch::Contains("out of range"));
    const std::vector<int64_t> twice = {3};
    REQUIRE(insert_motions(*lib, {}, {&*job, twice}).ok());
    // An item done already: another run of the same job wrote it (busy).
    CHECK(insert_motions(*lib, {}, {&*job, twice}).error().kind == ErrorKind::kBusy);
    CHECK(*done_item_count(*lib, *job) == 1);
}

TEST_CASE("the remaining items of a huge job are runs, taken a batch at a time", "[db][job]") {
    TempDir dir;
    auto lib = Library::open(dir / "huge.db", {.access = Access::kCreate});
    REQUIRE(lib.ok());
    constexpr int64_t kHuge = 1'000'000'000'000;  // `reachdb generate`'s largest --count
    auto job = open_job(*lib, "huge", kHuge);
    REQUIRE(job.ok());
    const std::vector<int64_t> done = {0, 1, 5, kHuge - 1};
    REQUIRE(insert_motions(*lib, {}, {&*job, done}).ok());
    auto left = remaining_items(*lib, *job);
    REQUIRE(left.ok());
    CHECK(left->count() == kHuge - 4);
    // Runs stop at done items: 2..4, then 6.. in pieces of at most 1000.
    const ItemRange a = left->take(1000);
    CHECK((a.first == 2 && a.end == 5));
    const ItemRange b = left->take(1000);
    CHECK((b.first == 6 && b.end == 1006));
    CHECK(left->count() == kHuge - 4 - 3 - 1000);
    const ItemRange rest = left->take(kHuge);
    CHECK((rest.first == 1006 && rest.end == kHuge - 1));
    CHECK(left->take(1).empty());
    CHECK(left->count() == 0);
}
