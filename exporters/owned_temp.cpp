#include "exporters/owned_temp.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>

#include "core/text.hpp"

namespace reachdb {

namespace fs = std::filesystem;

namespace {

// Whether process `pid` exists (EPERM: it does, under another user).
bool process_runs(pid_t pid) { return ::kill(pid, 0) == 0 || errno == EPERM; }

}  // namespace

std::string owned_temp_name(std::string_view prefix) { return cat(prefix, ::getpid()); }

OwnedTemps find_owned_temps(const fs::path& folder, std::string_view prefix) {
    OwnedTemps out;
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.compare(0, prefix.size(), prefix) != 0) continue;
        const char* first = name.data() + prefix.size();
        pid_t pid = 0;
        const auto [last, error] = std::from_chars(first, name.data() + name.size(), pid);
        if (error != std::errc() || last == first || pid <= 0) continue;
        (process_runs(pid) ? out.live : out.stale).push_back(it->path());
    }
    return out;
}

}  // namespace reachdb
