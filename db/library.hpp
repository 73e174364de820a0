#pragma once
// A motion library: one SQLite file (default "library.db") in WAL mode.
// Opening checks that the file is a reachdb library of a schema this build
// knows before anything is written, then applies pending migrations.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>

#include "core/result.hpp"
#include "db/sqlite.hpp"

namespace reachdb::db {

inline constexpr std::string_view kDefaultLibraryPath = "library.db";

enum class Access {
    kReadOnly,   // queries; fails on a library of an older schema instead of migrating it
    kReadWrite,  // an existing library; migrates an older schema
    kCreate,     // as kReadWrite, creating the file when missing
};

// synchronous=FULL syncs the WAL on every commit: a committed batch survives
// power loss. NORMAL syncs only at checkpoints: still never corrupt and safe
// against a killed process, but the last commits may roll back after a power
// cut or OS crash. FULL is the default for libraries; NORMAL is for scratch.
enum class Durability { kFull, kNormal };

struct OpenOptions {
    Access access = Access::kReadWrite;
    Durability durability = Durability::kFull;
    int busy_timeout_ms = 5000;  // how long a writer waits for another writer
    // Bulk loads: insert_motions writes each batch's goals into the R*Tree's
    // shadow tables in one pass (db/goal_rtree.hpp) and checks the tree
    // (rtreecheck) before the batch commits. Off: SQLite's own R*Tree insert,
    // one row at a time. Only for SQLite 3.24 to 3.40 (validate refuses it
    // elsewhere); measured in docs/database.md.
    bool bulk_goal_insert = false;

    Status validate() const;
};

class Library {
  public:
    static Result<Library> open(const std::filesystem::path& path, const OpenOptions& options = {});

    Library(Library&&) noexcept;
    Library& operator=(Library&&) noexcept;
    ~Library();

    Connection& connection() { return conn_; }
    const std::string& path() const { return conn_.path(); }
    bool read_only() const { return options_.access == Access::kReadOnly; }
    int schema_version() const { return schema_version_; }
    bool bulk_goal_insert() const { return options_.bulk_goal_insert; }

    // A prepared statement kept for the life of the library, found by its SQL.
    Result<Statement*> cached(std::string_view sql);

    // Humanoid skeleton ids by height, valid while the transaction that made
    // them stands; a rollback forgets them (see WriteTransaction).
    std::unordered_map<double, int64_t>& skeleton_cache() { return skeleton_cache_; }
    std::unordered_map<std::string, int64_t>& tag_cache() { return tag_cache_; }
    void forget_cached_ids();

  private:
    Library() = default;
    Connection conn_;
    OpenOptions options_;
    int schema_version_ = 0;
    std::map<std::string, std::unique_ptr<Statement>, std::less<>> statements_;
    std::unordered_map<double, int64_t> skeleton_cache_;
    std::unordered_map<std::string, int64_t> tag_cache_;
};

// BEGIN IMMEDIATE ... COMMIT: the write lock is taken at the start (waiting
// up to the busy timeout for another writer), so a batch never fails half-way
// for lack of the lock. Destroyed without commit() it rolls back.
class WriteTransaction {
  public:
    static Result<WriteTransaction> begin(Library& library);

    WriteTransaction(WriteTransaction&& other) noexcept
        : library_(std::exchange(other.library_, nullptr)) {}
    WriteTransaction& operator=(WriteTransaction&&) = delete;
    WriteTransaction(const WriteTransaction&) = delete;
    ~WriteTransaction();

    Status commit();
    void rollback();

  private:
    explicit WriteTransaction(Library* library) : library_(library) {}
    Library* library_ = nullptr;
};

// Current time as ISO 8601 UTC with milliseconds, e.g. 2026-12-14T16:44:00.123Z.
std::string utc_timestamp();

}  // namespace reachdb::db
