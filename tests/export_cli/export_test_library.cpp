// A library for the export tests: a sweep of synthetic humanoid motions on a
// 2 x 3 grid of height x goal.y at one velocity (plus two off-grid motions
// outside the sweep with the same parameters as each other, so a blend space
// of them has two clips on one point),
// inserted through db/motion_store.hpp. Poses are seeded random unit
// quaternions (tests/db/synthetic_motion.hpp): only the writers' agreement
// matters here, not whether the motion is a reach.
//   export_test_library LIBRARY
#include <cstdio>
#include <random>

#include "db/catalog.hpp"
#include "db/motion_store.hpp"
#include "tests/db/synthetic_motion.hpp"

using namespace reachdb;
using namespace reachdb::db;

namespace {
constexpr int kDenseFrames = 7;  // 0.2 s at 30 fps: short, so Blender checks stay quick
constexpr uint64_t kSeed = 20261214;
constexpr double kGridVelocityMps = 1.2;
}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: export_test_library LIBRARY\n");
        return 2;
    }
    auto lib = Library::open(argv[1], {.access = Access::kCreate});
    if (!lib) {
        std::fprintf(stderr, "export_test_library: %s\n", lib.error().message.c_str());
        return 2;
    }
    auto sweep = add_sweep(
        *lib,
        {.name = "grid-h-gy",
         .description = "height x goal.y test grid",
         .config_json = R"({"height_m":[1.6,1.8],"goal_y_m":[1.0,1.2,1.4],"seed":20261214})"});
    if (!sweep) {
        std::fprintf(stderr, "export_test_library: %s\n", sweep.error().message.c_str());
        return 2;
    }
    std::mt19937_64 rng(kSeed);
    std::vector<MotionRecord> records;
    int64_t seed = 0;
    for (double h : {1.6, 1.8})
        for (double gy : {1.0, 1.2, 1.4}) {
            MotionRecord r;
            r.motion = reachdb::testing::random_motion(rng, kDenseFrames);
            r.motion.params.height_m = h;
            r.motion.params.velocity_mps = kGridVelocityMps;
            r.motion.params.goal_ws = Vec3(0.35, gy, 0.45);
            r.sweep_id = *sweep;
            r.seed = ++seed;
            r.tags = {"grid"};
            records.push_back(std::move(r));
        }
    for (int i = 0; i < 2; ++i) {
        MotionRecord r;
        r.motion = reachdb::testing::random_motion(rng, kDenseFrames);
        r.motion.params.height_m = 1.7;
        r.motion.params.velocity_mps = 0.9;
        r.motion.params.goal_ws = Vec3(-0.3, 1.1, 0.4);
        r.tags = {"loose"};
        records.push_back(std::move(r));
    }
    auto ids = insert_motions(*lib, records);
    if (!ids) {
        std::fprintf(stderr, "export_test_library: %s\n", ids.error().message.c_str());
        return 1;
    }
    std::printf("%zu motions\n", ids->size());
    return 0;
}
