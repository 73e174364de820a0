#pragma once
// Temporaries named for the process that owns them: <prefix><pid>... . A run
// killed with -9 cannot remove its own; the next run of the same command
// removes those whose owner is gone and leaves those of a run still going.
// The pid is of this machine: a folder shared with another machine (NFS)
// sees its runs as gone.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace reachdb {

// prefix followed by this process's id.
std::string owned_temp_name(std::string_view prefix);

// The entries of `folder` named <prefix><pid>..., by whether their owner runs.
struct OwnedTemps {
    std::vector<std::filesystem::path> stale;  // the owner is gone
    std::vector<std::filesystem::path> live;   // the owner still runs
};
OwnedTemps find_owned_temps(const std::filesystem::path& folder, std::string_view prefix);

}  // namespace reachdb
