#include "db/library.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <system_error>

#include "core/text.hpp"
#include "db/goal_rtree.hpp"
#include "db/goal_sphere.hpp"
#include "db/schema.hpp"

namespace reachdb::db {

namespace {
// Page size of new libraries. Frame BLOBs are 4 KB (11 keyframes) to 26 KB
// (60 dense frames); larger pages pack them with fewer overflow pages and
// write calls, smaller pages keep R*Tree nodes small for fast goal queries.
// Measured with bench/db_bench (docs/database.md).
constexpr int kPageSizeBytes = 8192;
// Writers keep a batch's pages in memory instead of spilling them to the WAL
// part-way (SQLite's default cache is 2 MB).
constexpr int kWriterCacheKiB = 64 * 1024;
// Checkpoint the WAL into the file every 80 MB instead of SQLite's 8 MB:
// every batch rewrites R*Tree and index pages at random places, and each
// checkpoint copies a page once however many batches rewrote it. Measured:
// 13.1 to 11.0 KB written per keyframes-only motion (bench/db_bench). Commits
// still sync the WAL (synchronous=FULL); only the copy into the file waits.
constexpr int kWalAutocheckpointPages = 10000;
// Readers map the file instead of copying each page out of the OS cache
// with a read call: goal queries read one random motion row per result, and
// the copies were a third of their time (perf, docs/database.md). This is
// the most Debian's SQLite allows (SQLITE_MAX_MMAP_SIZE 0x7fff0000); pages
// past it are read as before. Writers keep plain I/O.
constexpr int64_t kReaderMmapBytes = 0x7fff0000;

// The file system holding `path` (its folder when the file is missing) is mounted read-only.
bool on_read_only_file_system(const std::filesystem::path& path, bool exists) {
    const std::filesystem::path probe =
        exists ? path : (path.has_parent_path() ? path.parent_path() : ".");
    struct statvfs st {};
    return statvfs(probe.c_str(), &st) == 0 && (st.f_flag & ST_RDONLY) != 0;
}

// We may write the library file and create files beside it (the -wal and
// -shm a WAL connection keeps while open).
bool writable_here(const std::filesystem::path& path) {
    const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
    return ::access(path.c_str(), W_OK) == 0 && ::access(folder.c_str(), W_OK) == 0;
}
}  // namespace

Status OpenOptions::validate() const {
    if (busy_timeout_ms < 0)
        return Error{cat("busy timeout ", busy_timeout_ms, " ms is negative: valid is 0 or more")};
    if (bulk_goal_insert && !goal_rtree_batch_supported())
        return unsupported_error(cat("the bulk goal insert needs SQLite 3.24 to 3.40, this is ",
                                     sqlite3_libversion(), ": leave it off"));
    return {};
}

Library::Library(Library&&) noexcept = default;
Library& Library::operator=(Library&&) noexcept = default;
Library::~Library() = default;

Result<Library> Library::open(const std::filesystem::path& path, const OpenOptions& options) {
    REACHDB_TRY(options.validate());
    const std::string name = path.string();
    std::error_code ec;
    const bool exists = std::filesystem::exists(path, ec);
    if (!exists && options.access != Access::kCreate)
        return io_error(cat("library '", name, "' does not exist"));
    if (exists && std::filesystem::is_directory(path, ec))
        return io_error(cat("library '", name, "' is a directory, not a file"));

    // A reader opens the file read-write where it may, and keeps to queries
    // with PRAGMA query_only: a read-only SQLite connection cannot remove
    // the -wal and -shm files when it closes, and would leave them beside
    // the library after every query.
    const bool read_write_reader = options.access == Access::kReadOnly && writable_here(path);
    auto mode = options.access == Access::kReadOnly && !read_write_reader
                    ? Connection::Mode::kReadOnly
                : options.access == Access::kCreate ? Connection::Mode::kReadWriteCreate
                                                    : Connection::Mode::kReadWrite;
    // SQLite cannot read a WAL library where it cannot create the -shm file,
    // unless told the file cannot change, which a read-only mount guarantees.
    if (on_read_only_file_system(path, exists)) {
        if (options.access != Access::kReadOnly)
            return io_error(cat("library '", name,
                                "' is on a read-only file system: this command writes to it"));
        const std::filesystem::path wal = name + "-wal";
        if (std::filesystem::exists(wal, ec) && std::filesystem::file_size(wal, ec) > 0)
            return io_error(cat("library '", name,
                                "' is on a read-only file system with unfinished writes in '",
                                wal.string(), "': open it once where it is writable"));
        mode = Connection::Mode::kImmutable;
    }
    Library lib;
    REACHDB_ASSIGN_OR_RETURN(lib.conn_, Connection::open(name, mode));
    lib.options_ = options;
    REACHDB_TRY(lib.conn_.check(sqlite3_busy_timeout(lib.conn_.handle(), options.busy_timeout_ms),
                                "cannot set the busy timeout"));
    REACHDB_TRY(register_goal_sphere(lib.conn_));

    // Read the header before writing anything: a file that is not a reachdb
    // library, or of a newer schema, must be left exactly as it was.
    auto not_ours = [&](std::string_view why) {
        return corrupt_error(cat("'", name, "' is not a reachdb library (", why, ")"));
    };
    // A header that cannot be read: damaged, not a database, or busy / unreadable.
    auto unreadable = [&](const Error& e) {
        const int code = sqlite3_errcode(lib.conn_.handle()) & 0xff;
        const std::string msg = sqlite3_errmsg(lib.conn_.handle());
        if (code == SQLITE_CORRUPT)
            return corrupt_error(
                cat("library '", name, "' is damaged (", msg, "): nothing was changed"));
        if (e.kind == ErrorKind::kBusy || e.kind == ErrorKind::kIo) return e;
        return not_ours(msg);
    };
    auto app_id = lib.conn_.query_int("PRAGMA application_id");
    if (!app_id) return unreadable(app_id.error());
    auto version = lib.conn_.query_int("PRAGMA user_version");
    if (!version) return unreadable(version.error());
    auto objects = lib.conn_.query_int("SELECT count(*) FROM sqlite_schema");
    if (!objects) return unreadable(objects.error());

    const bool empty = *app_id == 0 && *version == 0 && *objects == 0;
    if (empty) {
        if (options.access != Access::kCreate) return not_ours("it is an empty database");
    } else if (*app_id != kApplicationId) {
        return not_ours(
            cat("its application_id is ", *app_id, ", a reachdb library has ", kApplicationId));
    } else if (*version > kSchemaVersion) {
        return unsupported_error(cat("library '", name, "' has schema version ", *version,
                                     ", newer than this reachdb supports (", kSchemaVersion,
                                     "): use a newer reachdb"));
    } else if (*version < 1) {
        return not_ours(cat("its schema version is ", *version));
    }

    if (options.access == Access::kReadOnly) {
        if (*version < kSchemaVersion)
            return unsupported_error(
                cat("library '", name, "' has schema version ", *version, ", older than ",
                    kSchemaVersion,
                    ": migrate it with reachdb check --migrate (or any writing command)"));
        REACHDB_TRY(lib.conn_.exec(
            cat("PRAGMA foreign_keys = ON; PRAGMA query_only = ON; PRAGMA temp_store = MEMORY; "
                "PRAGMA mmap_size = ",
                kReaderMmapBytes)));
    } else {
        if (empty) REACHDB_TRY(lib.conn_.exec(cat("PRAGMA page_size = ", kPageSizeBytes)));
        {
            REACHDB_ASSIGN_OR_RETURN(Statement journal,
                                     lib.conn_.prepare("PRAGMA journal_mode = WAL"));
            REACHDB_ASSIGN_OR_RETURN(const bool row, journal.step());
            if (!row || journal.column_text(0) != "wal")
                return io_error(cat("library '", name, "': cannot switch to WAL journal mode"));
        }
        REACHDB_TRY(lib.conn_.exec(options.durability == Durability::kFull
                                       ? "PRAGMA synchronous = FULL"
                                       : "PRAGMA synchronous = NORMAL"));
        REACHDB_TRY(lib.conn_.exec(
            cat("PRAGMA foreign_keys = ON; PRAGMA temp_store = MEMORY; PRAGMA cache_size = ",
                -kWriterCacheKiB, "; PRAGMA wal_autocheckpoint = ", kWalAutocheckpointPages)));
        if (*version < kSchemaVersion)
            REACHDB_TRY(migrate(lib.conn_, schema_migrations(), kSchemaVersion));
    }
    REACHDB_ASSIGN_OR_RETURN(const int64_t final_version,
                             lib.conn_.query_int("PRAGMA user_version"));
    lib.schema_version_ = static_cast<int>(final_version);
    return lib;
}

Result<Statement*> Library::cached(std::string_view sql) {
    if (auto it = statements_.find(sql); it != statements_.end()) {
        it->second->reset();
        return it->second.get();
    }
    REACHDB_ASSIGN_OR_RETURN(Statement stmt, conn_.prepare(sql));
    auto owned = std::make_unique<Statement>(std::move(stmt));
    Statement* p = owned.get();
    statements_.emplace(std::string(sql), std::move(owned));
    return p;
}

void Library::forget_cached_ids() {
    skeleton_cache_.clear();
    tag_cache_.clear();
}

Result<WriteTransaction> WriteTransaction::begin(Library& library) {
    if (library.read_only()) return Error{cat("library '", library.path(), "' is open read-only")};
    if (auto s = library.connection().exec("BEGIN IMMEDIATE"); !s)
        return Error{cat(s.error().message, " (could not take the write lock)"), s.error().kind};
    return WriteTransaction(&library);
}

WriteTransaction::~WriteTransaction() { rollback(); }

Status WriteTransaction::commit() {
    if (!library_) return Error{"transaction already finished"};
    auto s = library_->connection().exec("COMMIT");
    if (!s) {
        rollback();
        return s;
    }
    library_ = nullptr;
    return {};
}

void WriteTransaction::rollback() {
    if (!library_) return;
    if (library_->connection().in_transaction()) (void)library_->connection().exec("ROLLBACK");
    library_->forget_cached_ids();
    library_ = nullptr;
}

std::string utc_timestamp() {
    using namespace std::chrono;
    const auto now = system_clock::now();
    const auto ms = duration_cast<milliseconds>(now.time_since_epoch()).count() % 1000;
    const std::time_t t = system_clock::to_time_t(now);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
    char out[40];
    std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms));
    return out;
}

}  // namespace reachdb::db
