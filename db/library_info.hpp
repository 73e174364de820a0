#pragma once
// What a library holds: counts by source and hand, the parameter ranges covered, the
// distribution of every quality metric, models, sweeps, tags and jobs.
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "db/library.hpp"

namespace reachdb::db {

// Over the motions where the value is set; all NaN when count is 0.
struct Distribution {
    int64_t count = 0;
    double min = NAN, median = NAN, p95 = NAN, max = NAN;
};

// Nearest-rank statistics of values (sorted in place).
Distribution distribution_of(std::vector<double>& values);

struct LibraryInfo {
    std::string path;
    int schema_version = 0;
    int64_t motion_count = 0;
    std::map<std::string, int64_t> count_by_source;  // "ground-truth", "network", "imported"
    std::map<std::string, int64_t> count_by_hand;    // "right", "left"
    // Parameter ranges: name (height, velocity, duration, goal-x, ...) -> distribution.
    std::vector<std::pair<std::string, Distribution>> parameters;
    // Quality metrics by query field name (goal-error, clearance, ...).
    std::vector<std::pair<std::string, Distribution>> metrics;
    struct Named {
        int64_t id = 0;
        std::string name;
        std::string detail;  // model checksum, sweep config, job progress
        int64_t motion_count = 0;
    };
    std::vector<Named> models, sweeps, tags, jobs;
};

Result<LibraryInfo> library_info(Library& library);

}  // namespace reachdb::db
