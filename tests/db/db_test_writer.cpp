// A writer for the durability test: inserts batches of synthetic motions as
// a resumable job and prints "committed <done items>" after each commit, so
// the test knows what must survive when it kills this process with SIGKILL.
#include <charconv>
#include <cstdio>
#include <string>

#include "db/job.hpp"
#include "db/motion_store.hpp"
#include "tests/db/synthetic_motion.hpp"

using namespace reachdb;
using namespace reachdb::db;

namespace {
int64_t to_int(const char* s) {
    int64_t v = -1;
    std::from_chars(s, s + std::char_traits<char>::length(s), v);
    return v;
}
}  // namespace

int main(int argc, char** argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: db_test_writer LIBRARY BATCH_SIZE BATCHES DENSE_FRAMES\n");
        return 2;
    }
    const int64_t batch = to_int(argv[2]), batches = to_int(argv[3]), dense = to_int(argv[4]);
    if (batch < 1 || batches < 1 || dense < 0) {
        std::fprintf(stderr, "db_test_writer: bad numbers\n");
        return 2;
    }
    auto lib = Library::open(argv[1], {.access = Access::kCreate});
    if (!lib) {
        std::fprintf(stderr, "db_test_writer: %s\n", lib.error().message.c_str());
        return 2;
    }
    auto job = open_job(*lib, "db_test_writer", batch * batches);
    if (!job) return 2;
    auto remaining = remaining_items(*lib, *job);
    if (!remaining) return 2;
    for (ItemRange run = remaining->take(batch); !run.empty(); run = remaining->take(batch)) {
        std::vector<int64_t> items;
        std::vector<MotionRecord> records;
        for (int64_t item = run.first; item < run.end; ++item) {
            items.push_back(item);
            std::mt19937_64 rng(static_cast<uint64_t>(item));
            MotionRecord r;
            r.motion = reachdb::testing::random_motion(rng, static_cast<int>(dense));
            r.seed = item;
            // Every fourth a left-hand reach with residuals before post-processing (schema 5).
            if (item % 4 == 3) {
                MotionMetrics& m = r.motion.metrics;
                r.motion.hand = Hand::kLeft;
                m.uncorrected_hand_position_error_m = 2 * m.hand_position_error_m;
                m.uncorrected_hand_rotation_error_rad = 2 * m.hand_rotation_error_rad;
                m.uncorrected_foot_slide_m = 2 * m.max_foot_slide_m;
            }
            records.push_back(std::move(r));
        }
        if (auto ids = insert_motions(*lib, records, {&*job, items}); !ids) {
            std::fprintf(stderr, "db_test_writer: %s\n", ids.error().message.c_str());
            return 1;
        }
        std::printf("committed %lld\n", static_cast<long long>(items.back() + 1));
        std::fflush(stdout);
    }
    return 0;
}
