#include <catch2/catch.hpp>

#include "db/library_check.hpp"
#include "db/motion_store.hpp"
#include "tests/db/synthetic_motion.hpp"
#include "tests/db/temp_dir.hpp"

using namespace reachdb;
using namespace reachdb::db;
using reachdb::testing::read_bytes;
using reachdb::testing::TempDir;
using reachdb::testing::write_bytes;

namespace {

// A library of 40 motions, checkpointed so the main file holds everything.
void make_library(const std::filesystem::path& path) {
    auto lib = Library::open(path, {.access = Access::kCreate});
    REQUIRE(lib.ok());
    std::mt19937_64 rng(8);
    std::vector<MotionRecord> records(40);
    for (auto& r : records) r.motion = reachdb::testing::random_motion(rng, 30);
    REQUIRE(insert_motions(*lib, records).ok());
    REQUIRE(lib->connection().exec("PRAGMA wal_checkpoint(TRUNCATE)").ok());
}

std::string joined(const CheckReport& r) {
    std::string s;
    for (const auto& p : r.problems) s += p + "\n";
    return s;
}

}  // namespace

TEST_CASE("a sound library passes every check", "[db][check]") {
    TempDir dir;
    make_library(dir / "ok.db");
    auto lib = Library::open(dir / "ok.db", {.access = Access::kReadOnly});
    REQUIRE(lib.ok());
    auto report = check_library(*lib);
    REQUIRE(report.ok());
    INFO(joined(*report));
    CHECK(report->ok());
    CHECK(report->motions_checked == 40);
    CHECK(report->frames_checked == 40 * (11 + 30));
}

TEST_CASE("domain checks find bad values that SQL let in", "[db][check]") {
    TempDir dir;
    make_library(dir / "bad.db");
    auto lib = Library::open(dir / "bad.db");
    REQUIRE(lib.ok());
    auto& c = lib->connection();
    std::string expect;
    SECTION("non-unit goal quaternion") {
        REQUIRE(c.exec("UPDATE motions SET goal_qw = 3 WHERE id = 5").ok());
        expect = "motion 5: goal rotation is not a unit quaternion";
    }
    SECTION("infinite metric") {
        REQUIRE(c.exec("UPDATE motions SET jerk_mps3 = 9e999 WHERE id = 6").ok());
        expect = "motion 6: jerk_mps3 is not a finite number";
    }
    SECTION("text in a number column") {
        REQUIRE(c.exec("UPDATE motions SET duration_s = 'long' WHERE id = 7").ok());
        expect = "motion 7: duration_s is not a finite number";
    }
    SECTION("frame BLOB of the wrong size") {
        REQUIRE(
            c.exec("UPDATE motion_frames SET frames = substr(frames, 1, 100) WHERE motion_id = 8")
                .ok());
        expect = "motion 8: frames: frame BLOB of 100 bytes does not match its header";
    }
    SECTION("frame count disagreeing with the row") {
        REQUIRE(c.exec("UPDATE motions SET frame_count = 31 WHERE id = 9").ok());
        expect = "motion 9: row says 31 frames, BLOB holds 30";
    }
    SECTION("non-finite value in a keyframe") {
        // Keyframe 0, entry 0 (root x): float bits 0x7fc00000 = NaN.
        REQUIRE(
            c.exec(
                 "UPDATE motion_frames SET keyframes = substr(keyframes, 1, 12) || X'0000C07F' || "
                 "substr(keyframes, 17) WHERE motion_id = 10")
                .ok());
        expect = "motion 10: keyframe 0 holds a non-finite value";
    }
    SECTION("goal R*Tree out of step") {
        REQUIRE(c.exec("DELETE FROM motion_goals WHERE id = 11").ok());
        expect = "motion 11: goal missing from the R*Tree";
    }
    SECTION("negative residual before post-processing") {
        REQUIRE(c.exec("UPDATE motions SET uncorrected_foot_slide_m = -0.5 WHERE id = 13").ok());
        expect = "motion 13: negative uncorrected residual";
    }
    SECTION("infinite residual before post-processing") {
        REQUIRE(c.exec("UPDATE motions SET uncorrected_hand_position_error_m = 9e999 WHERE id = 14")
                    .ok());
        expect = "motion 14: uncorrected_hand_position_error_m is not a finite number";
    }
    SECTION("unknown hand, past the column's CHECK") {
        REQUIRE(c.exec("PRAGMA ignore_check_constraints = ON; UPDATE motions SET hand = 'both' "
                       "WHERE id = 15")
                    .ok());
        expect = "motion 15: hand is neither 'right' nor 'left'";
    }
    SECTION("body height out of range") {
        REQUIRE(c.exec("UPDATE motions SET height_m = 0.3 WHERE id = 12").ok());
        expect = "motion 12: body height outside";
    }
    auto report = check_library(*lib);
    REQUIRE(report.ok());
    CHECK_FALSE(report->ok());
    CHECK_THAT(joined(*report), Catch::Contains(expect));
}

TEST_CASE("a truncated or scrambled file is a clear error, never a crash", "[db][check][corrupt]") {
    TempDir dir;
    const auto path = dir / "lib.db";
    make_library(path);
    const std::string bytes = read_bytes(path);
    REQUIRE(bytes.size() > 40000);

    auto open_and_check = [&]() -> std::string {
        auto lib = Library::open(path, {.access = Access::kReadOnly});
        if (!lib) return "open: " + lib.error().message;
        auto report = check_library(*lib);
        if (!report) return "check: " + report.error().message;
        return joined(*report);
    };
    SECTION("truncated to half") {
        write_bytes(path, bytes.substr(0, bytes.size() / 2));
        const std::string out = open_and_check();
        INFO(out);
        CHECK_FALSE(out.empty());
    }
    SECTION("truncated inside the header") {
        write_bytes(path, bytes.substr(0, 50));
        const std::string out = open_and_check();
        CHECK_THAT(out, Catch::Contains("open:"));
    }
    SECTION("a page of garbage in the middle") {
        std::string scrambled = bytes;
        for (size_t i = 4096 * 3; i < 4096 * 4; ++i)
            scrambled[i] = static_cast<char>(i * 7919 % 251);
        write_bytes(path, scrambled);
        const std::string out = open_and_check();
        INFO(out);
        CHECK_FALSE(out.empty());
    }
    SECTION("zero-length file") {
        write_bytes(path, "");
        CHECK_THAT(open_and_check(), Catch::Contains("is not a reachdb library"));
    }
}
