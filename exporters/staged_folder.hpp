#pragma once
// A folder of files that appears in its destination all together or not at
// all (the folder counterpart of atomic_file.hpp): files are written into a
// hidden temporary folder inside the destination (same file system, so
// renames are atomic), then renamed into it in the order given.
//
// Killed with -9: the temporary folder is named for its process
// (.reachdb-export-<pid>-XXXXXX) and the next create() in the destination
// removes those of processes gone. While files move, a marker
// .reachdb-publishing-<pid> in the destination lists them; the next
// create() finds a dead run's marker and removes the files it lists (its
// manifest among them), so the folder holds no half-published export and a
// re-run publishes in full.
#include <filesystem>
#include <string>
#include <vector>

#include "core/result.hpp"

namespace reachdb {

class StagedFolder {
  public:
    // Creates `destination` when missing and the hidden staging folder inside
    // it, after clearing what killed runs left there (above). Errors: kIo when
    // either cannot be created; kBusy while another run publishes into it.
    static Result<StagedFolder> create(const std::filesystem::path& destination);

    StagedFolder(StagedFolder&& other) noexcept;
    StagedFolder& operator=(StagedFolder&&) = delete;
    StagedFolder(const StagedFolder&) = delete;
    // Removes the temporary folder, and the destination when this created it
    // and nothing was published (so a failed run leaves no trace).
    ~StagedFolder();

    // Where the files are written before publish().
    const std::filesystem::path& staging() const { return staging_; }

    // Renames `files` (names inside staging()) into the destination, in
    // order: put the file that vouches for the others last. Refuses, before
    // moving any, when one exists there and !replace (kInvalidInput); a
    // rename failing midway moves the moved files back (kIo).
    Status publish(const std::vector<std::string>& files, bool replace);

  private:
    StagedFolder(std::filesystem::path destination, std::filesystem::path staging,
                 bool created_destination)
        : destination_(std::move(destination)),
          staging_(std::move(staging)),
          created_destination_(created_destination) {}

    std::filesystem::path destination_, staging_;
    bool created_destination_ = false;
    bool published_ = false;
};

}  // namespace reachdb
