// Motion library benchmark: bulk insert rates (keyframes only, and with 60
// dense frames) and goal query latencies (radius, k nearest) in a library of
// 1,000,000 motions. Figures recorded on docs/RESULTS.md ("Database").
//
//   build/bench/db_bench [--dir DIR] [--motions N] [--dense-motions N]
//                        [--query-library N] [--queries N] [--batch N]
//                        [--goals sqlite|bulk] [--pragmas SQL] [--reuse yes]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bench/process_cpu.hpp"
#include "db/library.hpp"
#include "db/motion_store.hpp"
#include "db/query.hpp"
#include "tests/db/synthetic_motion.hpp"

using namespace reachdb;
using namespace reachdb::db;
using Clock = std::chrono::steady_clock;

namespace {

struct Options {
    std::filesystem::path dir = std::filesystem::temp_directory_path() / "reachdb-bench";
    int64_t motions = 200000;       // keyframes-only insert
    int64_t dense_motions = 50000;  // insert with 60 dense frames
    int64_t query_library = 1000000;
    int queries = 500;
    int64_t batch = 2000;
    std::string pragmas;  // extra PRAGMAs after opening, for experiments
    bool reuse = false;   // query an existing query library in --dir instead of building it
    // --goals bulk: OpenOptions::bulk_goal_insert, each batch's goals written
    // into the R*Tree in one pass and checked; default sqlite: SQLite's own
    // R*Tree insert, one goal at a time (the store's default).
    bool bulk_goals = false;
};
Options g_options;

// Bytes this process has passed to write calls so far (/proc/self/io
// "wchar"): the WAL and the checkpoints into the library file.
double written_bytes() {
    std::FILE* f = std::fopen("/proc/self/io", "r");
    if (!f) return NAN;
    char key[64];
    unsigned long long v = 0;
    double out = NAN;
    while (std::fscanf(f, "%63s %llu", key, &v) == 2)
        if (std::string(key) == "wchar:") out = static_cast<double>(v);
    std::fclose(f);
    return out;
}

struct Timed {
    double wall_s = 0, cpu_s = 0, written = 0;
};

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

[[noreturn]] void die(const std::string& what) {
    std::fprintf(stderr, "db_bench: %s\n", what.c_str());
    std::exit(1);
}

void apply_extra_pragmas(Library& lib) {
    if (!g_options.pragmas.empty())
        if (auto s = lib.connection().exec(g_options.pragmas); !s) die(s.error().message);
}

Library open_fresh(const std::filesystem::path& path) {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
    auto lib =
        Library::open(path, {.access = Access::kCreate, .bulk_goal_insert = g_options.bulk_goals});
    if (!lib) die(lib.error().message);
    apply_extra_pragmas(*lib);
    return std::move(*lib);
}

// Insert count motions in batches; a pool of pre-generated frames is reused
// with fresh parameters so the timing is the store's, not the generator's.
Timed insert_motions_timed(Library& lib, int64_t count, int dense_frames, int64_t batch,
                           uint64_t seed) {
    std::mt19937_64 rng(seed);
    constexpr int kPool = 64;
    std::vector<Motion> pool;
    for (int i = 0; i < kPool; ++i)
        pool.push_back(reachdb::testing::random_motion(rng, dense_frames));
    std::vector<MotionRecord> records(static_cast<size_t>(batch));
    Timed t;
    for (int64_t done = 0; done < count;) {
        const int64_t n = std::min(batch, count - done);
        records.resize(static_cast<size_t>(n));
        for (int64_t i = 0; i < n; ++i) {
            MotionRecord& r = records[static_cast<size_t>(i)];
            r.motion = pool[static_cast<size_t>((done + i) % kPool)];
            r.motion.params = reachdb::testing::random_params(rng);
            r.motion.metrics = reachdb::testing::random_metrics(rng);
            r.seed = done + i;
        }
        const auto t0 = Clock::now();
        const double c0 = bench::process_cpu_seconds(), w0 = written_bytes();
        if (auto ids = insert_motions(lib, records); !ids) die(ids.error().message);
        t.wall_s += seconds_since(t0);
        t.cpu_s += bench::process_cpu_seconds() - c0;
        t.written += written_bytes() - w0;
        done += n;
    }
    return t;
}

void print_insert(const char* what, int64_t n, const Timed& t) {
    std::printf(
        "%-34s %8lld motions: %6.2f s wall = %7.0f motions/s; %6.2f s CPU = %7.0f motions/CPU-s; "
        "%5.1f KB written/motion\n",
        what, static_cast<long long>(n), t.wall_s, static_cast<double>(n) / t.wall_s, t.cpu_s,
        static_cast<double>(n) / t.cpu_s, t.written / static_cast<double>(n) / 1e3);
}

struct Latency {
    double median_ms = 0, p95_ms = 0, max_ms = 0, mean_rows = 0;
    double cpu_median_ms = 0;  // CPU time of the query's thread
};

double thread_cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

template <class MakeQuery>
Latency time_queries(Library& lib, int n, MakeQuery make) {
    std::vector<double> ms, cpu;
    double rows = 0;
    for (int i = 0; i < n; ++i) {
        const Query q = make(i);
        const auto t0 = Clock::now();
        const double c0 = thread_cpu_ms();
        auto r = run_query(lib, q);
        ms.push_back(seconds_since(t0) * 1000.0);
        cpu.push_back(thread_cpu_ms() - c0);
        if (!r) die(r.error().message);
        rows += static_cast<double>(r->size());
    }
    std::sort(ms.begin(), ms.end());
    std::sort(cpu.begin(), cpu.end());
    return {ms[ms.size() / 2], ms[static_cast<size_t>(0.95 * static_cast<double>(ms.size() - 1))],
            ms.back(), rows / n, cpu[cpu.size() / 2]};
}

void print_latency(const char* what, const Latency& l) {
    std::printf(
        "  %-44s median %7.3f ms  p95 %7.3f ms  max %7.3f ms  CPU median %6.3f ms  rows %.1f\n",
        what, l.median_ms, l.p95_ms, l.max_ms, l.cpu_median_ms, l.mean_rows);
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        const char* v = argv[i + 1];
        if (a == "--dir")
            o.dir = v;
        else if (a == "--motions")
            o.motions = std::atoll(v);
        else if (a == "--dense-motions")
            o.dense_motions = std::atoll(v);
        else if (a == "--query-library")
            o.query_library = std::atoll(v);
        else if (a == "--queries")
            o.queries = std::atoi(v);
        else if (a == "--batch")
            o.batch = std::atoll(v);
        else if (a == "--pragmas")
            o.pragmas = v;
        else if (a == "--reuse")
            o.reuse = std::string(v) == "yes";
        else if (a == "--goals" && (std::string(v) == "sqlite" || std::string(v) == "bulk"))
            o.bulk_goals = std::string(v) == "bulk";
        else
            die("unknown option " + a);
    }
    if (o.motions < 1 || o.dense_motions < 1 || o.query_library < 1 || o.queries < 1 || o.batch < 1)
        die("counts must be positive");
    g_options = o;
    std::filesystem::create_directories(o.dir);
    std::printf(
        "reachdb db_bench: SQLite %s, WAL, synchronous=FULL, batches of %lld motions, goals %s, "
        "in %s\n",
        sqlite3_libversion(), static_cast<long long>(o.batch),
        o.bulk_goals ? "bulk (checked per batch)" : "by SQLite's R*Tree", o.dir.c_str());

    const auto qpath = o.dir / "query-library.db";
    std::optional<Library> reused;
    if (o.reuse) {
        auto lib = Library::open(qpath, {.access = Access::kReadOnly});
        if (!lib) die(lib.error().message);
        apply_extra_pragmas(*lib);
        auto n = motion_count(*lib);
        if (!n || *n != o.query_library)
            die("--reuse yes: the query library does not hold --query-library motions");
        reused = std::move(*lib);
    } else {
        {
            Library lib = open_fresh(o.dir / "insert-keyframes.db");
            print_insert("insert, 11 keyframes only:", o.motions,
                         insert_motions_timed(lib, o.motions, 0, o.batch, 1));
        }
        {
            Library lib = open_fresh(o.dir / "insert-dense.db");
            print_insert("insert, 11 keyframes + 60 dense:", o.dense_motions,
                         insert_motions_timed(lib, o.dense_motions, 60, o.batch, 2));
        }

        // The query library: keyframes-only motions through the real insert path.
        Library built = open_fresh(qpath);
        print_insert("query library, 11 keyframes only:", o.query_library,
                     insert_motions_timed(built, o.query_library, 0, 10000, 3));
        if (auto s = built.connection().exec("PRAGMA wal_checkpoint(TRUNCATE)"); !s)
            die(s.error().message);
        std::printf("query library file: %.2f GB\n",
                    static_cast<double>(std::filesystem::file_size(qpath)) / 1e9);
    }
    if (!reused) {
        // Queries run in a read-only connection, as `reachdb query` opens one.
        auto lib = Library::open(qpath, {.access = Access::kReadOnly});
        if (!lib) die(lib.error().message);
        apply_extra_pragmas(*lib);
        reused = std::move(*lib);
    }
    Library& lib = *reused;
    std::mt19937_64 rng(4);
    std::vector<Vec3> points;
    for (int i = 0; i < o.queries; ++i) points.push_back(reachdb::testing::random_goal(rng));
    // Warm the page cache the way a second query would find it.
    (void)time_queries(lib, std::min(o.queries, 50), [&](int i) {
        Query q;
        q.goal_near = GoalNear{points[static_cast<size_t>(i)], std::nullopt, int64_t{8}};
        return q;
    });
    std::printf("goal queries, %d random points each:\n", o.queries);
    for (double r : {0.02, 0.05, 0.1}) {
        const Latency l = time_queries(lib, o.queries, [&](int i) {
            Query q;
            q.goal_near = GoalNear{points[static_cast<size_t>(i)], r, std::nullopt};
            return q;
        });
        char label[64];
        std::snprintf(label, sizeof label, "radius %.2f m", r);
        print_latency(label, l);
    }
    for (int64_t k : {int64_t{1}, int64_t{8}, int64_t{64}}) {
        const Latency l = time_queries(lib, o.queries, [&](int i) {
            Query q;
            q.goal_near = GoalNear{points[static_cast<size_t>(i)], std::nullopt, k};
            return q;
        });
        char label[64];
        std::snprintf(label, sizeof label, "k nearest, k = %lld", static_cast<long long>(k));
        print_latency(label, l);
    }
    print_latency(
        "k = 8 with height 1.7:1.8, velocity 1.0:1.5", time_queries(lib, o.queries, [&](int i) {
            Query q;
            q.goal_near = GoalNear{points[static_cast<size_t>(i)], std::nullopt, int64_t{8}};
            q.ranges = {{QueryField::kHeight, 1.7, 1.8}, {QueryField::kVelocity, 1.0, 1.5}};
            return q;
        }));
    print_latency("goal box 0.1 m cube", time_queries(lib, o.queries, [&](int i) {
                      Query q;
                      const Vec3& p = points[static_cast<size_t>(i)];
                      q.goal_box = GoalBox{p.array() - 0.05, p.array() + 0.05};
                      return q;
                  }));
    return 0;
}
