#pragma once
// A file path in the system temporary folder that is removed when the test
// is done with it, so repeated test runs leave nothing behind.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace reachdb::test {

class ScratchFile {
  public:
    explicit ScratchFile(const std::string& name)
        : path_(std::filesystem::temp_directory_path() /
                ("reachdb_" + std::to_string(::getpid()) + "_" + name)) {}
    ~ScratchFile() {
        std::error_code ec;
        std::filesystem::remove(path_, ec);
    }
    ScratchFile(const ScratchFile&) = delete;
    ScratchFile& operator=(const ScratchFile&) = delete;

    const std::filesystem::path& path() const { return path_; }

  private:
    std::filesystem::path path_;
};

}  // namespace reachdb::test
