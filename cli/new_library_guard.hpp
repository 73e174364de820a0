#pragma once
// A library file a command creates and stores nothing in is removed again
// when the command fails, so a refused `import`, `sweep`, `generate` or
// `synth --library` leaves no empty library behind. Declare it before the
// Library, so the library is closed first.
#include <filesystem>
#include <string>
#include <system_error>

namespace reachdb::cli {

class NewLibraryGuard {
  public:
    explicit NewLibraryGuard(std::filesystem::path path) : path_(std::move(path)) {
        std::error_code ec;
        created_ = !std::filesystem::exists(path_, ec) && !ec;
    }
    NewLibraryGuard(const NewLibraryGuard&) = delete;
    NewLibraryGuard& operator=(const NewLibraryGuard&) = delete;
    ~NewLibraryGuard() {
        if (!created_ || kept_) return;
        std::error_code ec;
        for (const char* suffix : {"", "-wal", "-shm", "-journal"})
            std::filesystem::remove(path_.string() + suffix, ec);
    }
    // The command stored something (or finished): the file stays.
    void keep() { kept_ = true; }

  private:
    std::filesystem::path path_;
    bool created_ = false;
    bool kept_ = false;
};

}  // namespace reachdb::cli
