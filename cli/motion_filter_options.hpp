#pragma once
// The motion filter options shared by `reachdb query`, `export`, `preview` and `view`:
// ranges, goal box / radius / k nearest, source, model, sweep, tags, order
// and limit, parsed into a db::Query. One place, so both commands accept
// exactly the same filters.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "db/library.hpp"
#include "db/query.hpp"

namespace reachdb::cli {

struct MotionFilterOptions {
    // Ranges as "MIN:MAX", either end may be empty ("1.7:", ":1.8").
    std::string height, velocity, duration;
    std::vector<std::string> ranges;  // "FIELD=MIN:MAX" for any query field
    // Metric bounds (upper for errors and costs, lower for margins).
    std::string max_goal_error, max_rotation_error, min_clearance, max_foot_slide,
        max_limit_violation, min_com_margin, max_jerk, max_straightness;
    std::string goal_box;   // "X0,Y0,Z0:X1,Y1,Z1"
    std::string goal_near;  // "X,Y,Z"
    std::string radius;     // metres, with goal_near
    std::string k;          // count of nearest goals, with goal_near
    std::string source;     // ground-truth, network, imported, knn, rbf, barycentric
    std::string hand;       // right, left
    std::string model;      // id or name
    std::string sweep;      // name
    std::string sweep_id;   // id
    std::vector<std::string> tags;
    std::string order;  // a query field
    bool descending = false;
    std::string limit;
};

// Register the filter options on a subcommand; the options object is filled
// when the command line is parsed.
std::shared_ptr<MotionFilterOptions> add_motion_filter_options(CLI::App* command);

// The query the options describe; bad values are errors naming the option.
Result<db::Query> to_query(const MotionFilterOptions& options);

// "--ids 3,4 -": motion ids separated by commas or whitespace; "-" reads
// more from `in` (stdin). Errors name the bad id; at least one is needed.
Result<std::vector<int64_t>> parse_motion_ids(const std::vector<std::string>& args,
                                              std::istream& in);

// The motions a command works on (export, preview, view): those matching the
// filters, or with --ids (`ids` non-empty, read as parse_motion_ids) each id
// in the order given, once, each also matching the filters. Fails when none
// match, saying there is nothing to `what` ("export").
Result<std::vector<db::MotionSummary>> select_motions(db::Library& library,
                                                      const std::vector<std::string>& ids,
                                                      const MotionFilterOptions& filters,
                                                      std::string_view what, std::istream& in);

}  // namespace reachdb::cli
