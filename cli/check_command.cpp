// reachdb check: SQLite's integrity check plus the domain checks of
// db/library_check.hpp. Exit 0 when sound, 1 with the problems listed,
// else the code of the error that stopped it (cli/exit_codes.hpp).
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "core/text.hpp"
#include "db/library.hpp"
#include "db/library_check.hpp"

namespace reachdb::cli {

namespace {

struct CheckOptions {
    std::string library = std::string(db::kDefaultLibraryPath);
};

// The number of problems; the library is closed on return.
size_t run_check(const CheckOptions& o) {
    auto lib = unwrap(db::Library::open(o.library, {.access = db::Access::kReadOnly}));
    auto report = unwrap(db::check_library(lib));
    // Problems quote names from the file (joints, imported file names).
    for (const auto& p : report.problems)
        std::cout << printable(o.library) << ": " << printable(p) << '\n';
    std::cout << o.library << ": " << (report.ok() ? "ok" : "PROBLEMS FOUND") << " ("
              << report.motions_checked << " motions, " << report.frames_checked
              << " frames checked"
              << (report.ok() ? ""
                              : ", " + std::to_string(report.problems.size()) + " problem lines")
              << ")\n";
    return report.problems.size();
}

}  // namespace

void add_check_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "check", "Check a library: integrity, finite values, unit quaternions, frame BLOBs");
    auto o = std::make_shared<CheckOptions>();
    cmd->add_option("library", o->library, "Library file")->capture_default_str();
    cmd->callback([o] {
        if (run_check(*o) > 0) throw CommandExit{kExitProblemsFound};
    });
}

}  // namespace reachdb::cli
