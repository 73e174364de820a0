// reachdb check: SQLite's integrity check plus the domain checks of
// db/library_check.hpp. Exit 0 when sound, 1 with the problems listed,
// else the code of the error that stopped it (cli/exit_codes.hpp).
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "cli/result_output.hpp"
#include "core/text.hpp"
#include "db/library.hpp"
#include "db/library_check.hpp"

namespace reachdb::cli {

namespace {

struct CheckOptions {
    std::string library = std::string(db::kDefaultLibraryPath);
    bool json = false;
    bool migrate = false;
};

// The number of problems; the library is closed on return.
size_t run_check(const CheckOptions& o) {
    if (o.migrate) {
        // A writing open migrates an older schema in one transaction (db/schema.hpp).
        auto writer = unwrap(db::Library::open(o.library, {.access = db::Access::kReadWrite}));
        std::cerr << "reachdb: " << o.library << " is at schema version " << writer.schema_version()
                  << "\n";
    }
    auto lib = unwrap(db::Library::open(o.library, {.access = db::Access::kReadOnly}));
    auto report = unwrap(db::check_library(lib));
    ResultOutput out(o.json);
    // Problems quote names from the file (joints, imported file names).
    nlohmann::ordered_json problems = nlohmann::ordered_json::array();
    for (const auto& p : report.problems) {
        out.line(cat(printable(o.library), ": ", printable(p)));
        problems.push_back(printable(p));
    }
    out.line(cat(o.library, ": ", report.ok() ? "ok" : "PROBLEMS FOUND", " (",
                 report.motions_checked, " motions, ", report.frames_checked, " frames checked",
                 report.ok() ? "" : cat(", ", report.problems.size(), " problem lines"), ")"));
    out.fields() = {{"library", printable(o.library)},
                    {"ok", report.ok()},
                    {"motions_checked", report.motions_checked},
                    {"frames_checked", report.frames_checked},
                    {"problems", problems}};
    out.finish();
    return report.problems.size();
}

}  // namespace

void add_check_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "check", "Check a library: integrity, finite values, unit quaternions, frame BLOBs");
    auto o = std::make_shared<CheckOptions>();
    cmd->add_option("library", o->library, "Library file")->capture_default_str();
    cmd->add_flag("--migrate", o->migrate,
                  "First migrate a library of an older schema to this build's (in one "
                  "transaction), then check it");
    add_json_flag(cmd, o->json);
    cmd->callback([o] {
        if (run_check(*o) > 0) throw CommandExit{kExitProblemsFound};
    });
}

}  // namespace reachdb::cli
