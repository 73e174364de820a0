// reachdb: builds databases of natural reach motions and exports them.
#include <exception>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/command_failed.hpp"
#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "core/text.hpp"
#include "core/utf8.hpp"

namespace {
// `reachdb --help` lists each command with the first line of its description;
// `reachdb COMMAND --help` shows all of it.
class CommandListFormatter : public CLI::Formatter {
  public:
    std::string make_subcommand(const CLI::App* sub) const override {
        std::stringstream out;
        const std::string& d = sub->get_description();
        CLI::detail::format_help(out, sub->get_display_name(true), d.substr(0, d.find('\n')),
                                 column_width_);
        return out.str();
    }
};
}  // namespace

int main(int argc, char** argv) {
    namespace cli = reachdb::cli;
    CLI::App app{"reachdb: databases of natural human reach motions", "reachdb"};
    app.formatter(std::make_shared<CommandListFormatter>());
    app.set_version_flag("--version", std::string("reachdb ") + REACHDB_VERSION);
    app.require_subcommand(1);
    // In workflow order, which `reachdb --help` keeps: make, learn, use, look, maintain.
    cli::add_generate_command(app);
    cli::add_train_command(app);
    cli::add_eval_command(app);
    cli::add_dataset_command(app);
    cli::add_synth_command(app);
    cli::add_blend_command(app);
    cli::add_sweep_command(app);
    cli::add_query_command(app);
    cli::add_info_command(app);
    cli::add_export_command(app);
    cli::add_export_model_command(app);
    cli::add_preview_command(app);
    cli::add_view_command(app);
    cli::add_import_command(app);
    cli::add_merge_command(app);
    cli::add_check_command(app);
    cli::add_skeleton_command(app);
    // Names and paths go into JSON (info --json, manifests), which holds
    // only UTF-8: refused here rather than failing in a writer later.
    for (int i = 1; i < argc; ++i)
        if (auto s = reachdb::check_utf8("argument", argv[i]); !s) {
            std::cerr << "reachdb: " << s.error().message << "\n";
            return cli::kExitBadInput;
        }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // Messages quote user and file text: printed with its control bytes escaped.
        std::cerr << "reachdb: " << reachdb::printable(e.what()) << "\n";
        return cli::kExitBadInput;
    } catch (const cli::CommandExit& e) {
        return e.code;
    } catch (const cli::CommandFailed& e) {
        std::cerr << "reachdb: " << reachdb::printable(e.error.message) << "\n";
        return cli::exit_code(e.error.kind);
    } catch (const std::exception& e) {
        // Last resort: a bug, not an outcome; one line instead of an abort.
        std::cerr << "reachdb: internal error: " << reachdb::printable(e.what()) << "\n";
        return cli::kExitInternal;
    }
    return cli::kExitOk;
}
