#include "exporters/staged_folder.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/text.hpp"

namespace reachdb {

namespace fs = std::filesystem;

Result<StagedFolder> StagedFolder::create(const fs::path& destination) {
    std::error_code ec;
    const bool created = !fs::exists(destination, ec);
    fs::create_directories(destination, ec);
    if (ec)
        return io_error(cat("'", destination.string(), "' cannot be created (", ec.message(), ")"));
    std::string pattern = (destination / ".reachdb-export-XXXXXX").string();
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
    std::vector<std::string> moved;
    for (const std::string& f : files) {
        std::error_code ec;
        fs::rename(staging_ / f, destination_ / f, ec);
        if (ec) {
            const std::string reason = ec.message();
            for (const std::string& back : moved)
                fs::rename(destination_ / back, staging_ / back, ec);
            return io_error(
                cat("cannot move ", f, " into '", destination_.string(), "' (", reason, ")"));
        }
        moved.push_back(f);
    }
    published_ = true;
    return Status::success();
}

}  // namespace reachdb
