// reachdb query: motions of a library by parameters, metrics, goal position
// and provenance, as a table, CSV, JSON or ids (docs/database.md).
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/motion_filter_options.hpp"
#include "cli/motion_output.hpp"
#include "db/library.hpp"
#include "db/query.hpp"

namespace reachdb::cli {

namespace {

struct QueryOptions {
    std::string library = std::string(db::kDefaultLibraryPath);
    bool json = false, csv = false, ids = false;
};

void run_query(const QueryOptions& o, const MotionFilterOptions& filters) {
    auto query = unwrap(to_query(filters));
    auto lib = unwrap(db::Library::open(o.library, {.access = db::Access::kReadOnly}));
    auto rows = unwrap(db::run_query(lib, query));
    const MotionOutput format = o.json  ? MotionOutput::kJson
                                : o.csv ? MotionOutput::kCsv
                                : o.ids ? MotionOutput::kIds
                                        : MotionOutput::kTable;
    write_motions(std::cout, rows, format, query.goal_near.has_value());
}

}  // namespace

void add_query_command(CLI::App& app) {
    auto* cmd =
        app.add_subcommand("query", "Find motions in a library by parameters, metrics and goal");
    auto o = std::make_shared<QueryOptions>();
    cmd->add_option("library", o->library, "Library file")->capture_default_str();
    auto filters = add_motion_filter_options(cmd);
    auto* json = cmd->add_flag("--json", o->json, "Print JSON");
    auto* csv = cmd->add_flag("--csv", o->csv, "Print CSV with every column");
    auto* ids = cmd->add_flag("--ids", o->ids, "Print motion ids, one a line (for reachdb export)");
    json->excludes(csv)->excludes(ids);
    csv->excludes(ids);
    cmd->callback([o, filters] { run_query(*o, *filters); });
}

}  // namespace reachdb::cli
