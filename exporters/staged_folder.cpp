#include "exporters/staged_folder.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "core/text.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/owned_temp.hpp"

namespace reachdb {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kStagingPrefix = ".reachdb-export-";
constexpr std::string_view kPublishingPrefix = ".reachdb-publishing-";

// Clears what killed runs left in `destination`: the files a dead run was
// publishing (listed in its marker), then its staging folders.
Status clear_killed_runs(const fs::path& destination) {
    const OwnedTemps markers = find_owned_temps(destination, kPublishingPrefix);
    if (!markers.live.empty())
        return busy_error(cat("'", destination.string(), "' is being published into by ",
                              markers.live.front().filename().string(),
                              ": another export is writing there"));
    std::error_code ec;
    for (const fs::path& marker : markers.stale) {
        std::ifstream in(marker);
        for (std::string file; std::getline(in, file);)
            if (!file.empty() && file.find('/') == std::string::npos)
                fs::remove(destination / file, ec);
        fs::remove(marker, ec);
    }
    for (const fs::path& staging : find_owned_temps(destination, kStagingPrefix).stale)
        fs::remove_all(staging, ec);
    return {};
}

}  // namespace

Result<StagedFolder> StagedFolder::create(const fs::path& destination) {
    std::error_code ec;
    const bool created = !fs::exists(destination, ec);
    fs::create_directories(destination, ec);
    if (ec)
        return io_error(cat("'", destination.string(), "' cannot be created (", ec.message(), ")"));
    REACHDB_TRY(clear_killed_runs(destination));
    std::string pattern = (destination / cat(owned_temp_name(kStagingPrefix), "-XXXXXX")).string();
    if (!::mkdtemp(pattern.data())) {
        const std::string reason = std::strerror(errno);
        if (created) fs::remove(destination, ec);
        return io_error(cat("'", destination.string(), "' is not writable (", reason, ")"));
    }
    return StagedFolder(destination, fs::path(pattern), created);
}

StagedFolder::StagedFolder(StagedFolder&& other) noexcept
    : destination_(std::move(other.destination_)),
      staging_(std::move(other.staging_)),
      created_destination_(other.created_destination_),
      published_(other.published_) {
    other.staging_.clear();
}

StagedFolder::~StagedFolder() {
    if (staging_.empty()) return;  // moved from
    std::error_code ec;
    fs::remove_all(staging_, ec);
    if (created_destination_ && !published_) fs::remove(destination_, ec);  // only when empty
}

Status StagedFolder::publish(const std::vector<std::string>& files, bool replace) {
    if (!replace)
        for (const std::string& f : files)
            if (fs::exists(destination_ / f))
                return Error{cat("'", (destination_ / f).string(),
                                 "' exists: export into an empty folder or pass --force")};
    // The marker is written in staging and renamed in, so a kill leaves it whole or not at all.
    const std::string marker = owned_temp_name(kPublishingPrefix);
    std::string listing;
    for (const std::string& f : files) listing += f + "\n";
    REACHDB_TRY(write_file_atomic(staging_ / marker, listing));
    std::error_code ec;
    fs::rename(staging_ / marker, destination_ / marker, ec);
    if (ec)
        return io_error(cat("cannot write in '", destination_.string(), "' (", ec.message(), ")"));
    std::vector<std::string> moved;
    for (const std::string& f : files) {
        fs::rename(staging_ / f, destination_ / f, ec);
        if (ec) {
            const std::string reason = ec.message();
            for (const std::string& back : moved)
                fs::rename(destination_ / back, staging_ / back, ec);
            fs::remove(destination_ / marker, ec);
            return io_error(
                cat("cannot move ", f, " into '", destination_.string(), "' (", reason, ")"));
        }
        moved.push_back(f);
    }
    fs::remove(destination_ / marker, ec);
    published_ = true;
    return Status::success();
}

}  // namespace reachdb
