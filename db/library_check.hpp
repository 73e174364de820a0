#pragma once
// Whole-library checks: SQLite's integrity_check, foreign keys and the
// R*Tree, then the domain: finite numbers, unit quaternions, parameters in
// range, frame BLOBs whose headers and sizes agree with the motion rows.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/pose.hpp"
#include "core/result.hpp"
#include "db/library.hpp"

namespace reachdb::db {

struct CheckReport {
    std::vector<std::string> problems;  // one line each; empty when the library is sound
    int64_t motions_checked = 0;
    int64_t frames_checked = 0;  // keyframes + dense frames decoded

    bool ok() const { return problems.empty(); }
};

// The first pose frame no motion may hold (a non-finite value, a joint
// quaternion off unit length), or nullopt: `kind` groups the problem, `line`
// names the frame and joint ("frame 3 joint Hips quaternion has norm 2: ...").
// `what` is "frame" or "keyframe". `reachdb merge` checks with it too.
struct FrameProblem {
    std::string kind, line;
};
std::optional<FrameProblem> pose_frames_problem(std::span<const PoseVector> frames,
                                                std::string_view what);

// Problems found are the report; an error means the checks could not run.
Result<CheckReport> check_library(Library& library);

}  // namespace reachdb::db
