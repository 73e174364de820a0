#pragma once
// Whole-library checks: SQLite's integrity_check, foreign keys and the
// R*Tree, then the domain: finite numbers, unit quaternions, parameters in
// range, frame BLOBs whose headers and sizes agree with the motion rows.
#include <cstdint>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "db/library.hpp"

namespace reachdb::db {

struct CheckReport {
    std::vector<std::string> problems;  // one line each; empty when the library is sound
    int64_t motions_checked = 0;
    int64_t frames_checked = 0;  // keyframes + dense frames decoded

    bool ok() const { return problems.empty(); }
};

// Problems found are the report; an error means the checks could not run.
Result<CheckReport> check_library(Library& library);

}  // namespace reachdb::db
