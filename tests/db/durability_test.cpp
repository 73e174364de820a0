// Committed batches survive a kill -9 of the writer, and the library passes
// every check afterwards; a killed batch leaves nothing behind.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "db/job.hpp"
#include "db/library_check.hpp"
#include "db/motion_store.hpp"
#include "tests/db/temp_dir.hpp"

using namespace reachdb;
using namespace reachdb::db;
using reachdb::testing::TempDir;

namespace {

constexpr int64_t kBatch = 50;
constexpr int64_t kBatches = 400;
constexpr int kCommitsBeforeKill = 5;

struct Killed {
    int64_t committed_items = 0;  // the last "committed" line read before the kill
    bool was_killed = false;
};

// Start the writer, wait until it has committed a few batches, SIGKILL it.
Killed run_and_kill(const std::filesystem::path& library) {
    int out[2];
    REQUIRE(pipe(out) == 0);
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        dup2(out[1], STDOUT_FILENO);
        close(out[0]);
        close(out[1]);
        execl(REACHDB_TEST_WRITER, REACHDB_TEST_WRITER, library.c_str(),
              std::to_string(kBatch).c_str(), std::to_string(kBatches).c_str(), "30",
              static_cast<char*>(nullptr));
        _exit(127);
    }
    close(out[1]);
    FILE* in = fdopen(out[0], "r");
    Killed k;
    char line[128];
    int commits = 0;
    while (commits < kCommitsBeforeKill && std::fgets(line, sizeof line, in)) {
        long long n = 0;
        if (std::sscanf(line, "committed %lld", &n) == 1) {
            k.committed_items = n;
            ++commits;
        }
    }
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    k.was_killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
    // Lines written before the kill may still be in the pipe.
    while (std::fgets(line, sizeof line, in)) {
        long long n = 0;
        if (std::sscanf(line, "committed %lld", &n) == 1) k.committed_items = n;
    }
    std::fclose(in);
    return k;
}

}  // namespace

TEST_CASE("committed batches survive kill -9 and the library checks clean", "[db][durability]") {
    TempDir dir;
    const auto path = dir / "library.db";
    for (int round = 0; round < 3; ++round) {
        INFO("round " << round);
        const Killed k = run_and_kill(path);
        REQUIRE(k.was_killed);
        REQUIRE(k.committed_items >= kCommitsBeforeKill * kBatch);

        auto lib = Library::open(path, {.access = Access::kReadOnly});
        REQUIRE(lib.ok());
        auto report = check_library(*lib);
        REQUIRE(report.ok());
        for (const auto& p : report->problems) FAIL(p);
        // Everything reported committed is there; whatever else is there is
        // whole batches (a batch in flight at the kill is all or nothing).
        const int64_t n = *motion_count(*lib);
        CHECK(n >= k.committed_items);
        CHECK(n % kBatch == 0);
        CHECK(*lib->connection().query_int("SELECT count(*) FROM job_items") == n);
        CHECK(*lib->connection().query_int("SELECT count(*) FROM motion_frames") == n);
        CHECK(*lib->connection().query_int("SELECT count(*) FROM motion_goals") == n);
        // Item i is the motion with seed i: nothing repeated, nothing skipped.
        CHECK(*lib->connection().query_int("SELECT count(DISTINCT seed) FROM motions") == n);
        CHECK(*lib->connection().query_int("SELECT max(seed) FROM motions") == n - 1);
    }
    // The real CLI agrees.
    const std::string cmd =
        std::string(REACHDB_BINARY) + " check " + path.string() + " > /dev/null";
    CHECK(std::system(cmd.c_str()) == 0);
}
