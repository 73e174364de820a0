#pragma once
// File names of exported clips (docs/export.md, "File names"): stems only,
// the caller adds the format's extension.
#include <cstdint>
#include <string>

#include "core/math.hpp"

namespace reachdb {

// reach_000042_h1.80_v1.20_g+0.35+1.10+0.45: motion id, body height (m),
// peak palm speed (m/s), goal position (m, world space).
std::string reach_clip_stem(int64_t motion_id, double height_m, double velocity_mps,
                            const Vec3& goal_ws);

// imported_000007_walk: motion id and the original file's stem, with
// characters other than letters, digits, '-' and '_' as '_', at most 60 kept.
std::string imported_clip_stem(int64_t motion_id, const std::string& original_file_name);

}  // namespace reachdb
