#pragma once
// Query results as a table, CSV, JSON or bare ids (for `reachdb export`).
#include <iosfwd>
#include <span>

#include "db/query.hpp"

namespace reachdb::cli {

enum class MotionOutput { kTable, kCsv, kJson, kIds };

// with_distance adds the goal distance column (queries with --goal-near).
void write_motions(std::ostream& out, std::span<const db::MotionSummary> rows, MotionOutput format,
                   bool with_distance);

}  // namespace reachdb::cli
