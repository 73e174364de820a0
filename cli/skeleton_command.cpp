// reachdb skeleton: placeholder until the BVH writer lands.
#include "cli/commands.hpp"
#include "core/skeleton.hpp"

namespace reachdb::cli {

void add_skeleton_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("skeleton", "Write the rest skeleton of a body height");
    auto height = std::make_shared<double>(1.75);
    cmd->add_option("--height", *height, "Body height in metres (1.40 to 2.10)");
    cmd->callback([height] {
        if (auto s = make_skeleton(*height); !s) throw UsageError(s.error().message);
    });
}

}  // namespace reachdb::cli
