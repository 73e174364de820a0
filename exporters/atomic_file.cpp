#include "exporters/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "core/text.hpp"

namespace reachdb {

Status write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        return Error{cat("output ", path, " is a directory: valid is a file path")};
    const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
    if (!std::filesystem::is_directory(folder, ec))
        return Error{cat("output folder ", folder, " does not exist")};
    std::string name = path.filename().string();
    name.insert(0, ".").append(".XXXXXX");  // hidden temporary beside the target
    std::string temp = (folder / name).string();
    const int fd = ::mkstemp(temp.data());
    if (fd < 0) return io_error(cat("cannot write in ", folder, ": ", std::strerror(errno)));
    size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const std::string reason = std::strerror(errno);
            ::close(fd);
            ::unlink(temp.c_str());
            return io_error(cat("cannot write ", path, ": ", reason));
        }
        written += static_cast<size_t>(n);
    }
    ::fchmod(fd, 0644);
    const bool synced = ::fsync(fd) == 0;
    ::close(fd);
    if (!synced || ::rename(temp.c_str(), path.c_str()) != 0) {
        const std::string reason = std::strerror(errno);
        ::unlink(temp.c_str());
        return io_error(cat("cannot write ", path, ": ", reason));
    }
    return {};
}

}  // namespace reachdb
