// reachdb: builds databases of natural reach motions and exports them.
#include <iostream>

#include "cli/commands.hpp"

namespace {
// Exit codes: 0 success, 1 a check that found problems, 2 bad input or failure.
constexpr int kExitBadInput = 2;
}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"reachdb: databases of natural human reach motions", "reachdb"};
    app.set_version_flag("--version", std::string("reachdb ") + REACHDB_VERSION);
    app.require_subcommand(1);
    reachdb::cli::add_skeleton_command(app);
    reachdb::cli::add_query_command(app);
    reachdb::cli::add_info_command(app);
    reachdb::cli::add_check_command(app);
    reachdb::cli::add_import_command(app);
    reachdb::cli::add_export_command(app);
    reachdb::cli::add_generate_command(app);
    reachdb::cli::add_merge_command(app);
    reachdb::cli::add_synth_command(app);
    reachdb::cli::add_sweep_command(app);
    reachdb::cli::add_train_command(app);
    reachdb::cli::add_eval_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "reachdb: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const reachdb::cli::CommandExit& e) {
        return e.code;
    } catch (const reachdb::cli::UsageError& e) {
        std::cerr << "reachdb: " << e.what() << "\n";
        return kExitBadInput;
    }
    return 0;
}
