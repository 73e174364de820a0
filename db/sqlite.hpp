#pragma once
// A thin RAII layer over the SQLite C API: a connection, prepared statements
// with bound parameters, and every failure returned as a Result naming the
// SQL that failed and SQLite's message. No exceptions, no user SQL.
#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "core/result.hpp"

namespace reachdb::db {

class Statement;

// One open SQLite connection. Move-only; closes on destruction.
class Connection {
  public:
    // kImmutable: read-only, and SQLite told the file cannot change (no locks,
    // no -shm file): for a file on a read-only file system, where a WAL
    // library cannot otherwise be read.
    enum class Mode { kReadOnly, kImmutable, kReadWrite, kReadWriteCreate };

    // `path` is a file name taken literally, never an SQLite URI ("file:x.db"
    // opens the file named "file:x.db").
    static Result<Connection> open(const std::string& path, Mode mode);

    Connection() = default;
    Connection(Connection&& other) noexcept
        : db_(std::exchange(other.db_, nullptr)), path_(std::move(other.path_)) {}
    Connection& operator=(Connection&& other) noexcept;
    Connection(const Connection&) = delete;
    Connection& operator=(const Connection&) = delete;
    ~Connection();

    // Run SQL without parameters or results (may hold several statements).
    Status exec(std::string_view sql);
    Result<Statement> prepare(std::string_view sql);
    // The single integer a statement like "PRAGMA user_version" returns.
    Result<int64_t> query_int(std::string_view sql);

    int64_t last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }
    bool in_transaction() const { return sqlite3_get_autocommit(db_) == 0; }
    sqlite3* handle() const { return db_; }
    const std::string& path() const { return path_; }

    // Nothing for SQLITE_OK, else the Error (its kind from rc) naming what failed.
    Status check(int rc, std::string_view what) const;

  private:
    sqlite3* db_ = nullptr;
    std::string path_;
};

// A prepared statement. Bind indices start at 1, column indices at 0.
class Statement {
  public:
    Statement() = default;
    Statement(Statement&& other) noexcept
        : stmt_(std::exchange(other.stmt_, nullptr)),
          conn_(other.conn_),
          bind_rc_(other.bind_rc_),
          bind_index_(other.bind_index_),
          step_rc_(other.step_rc_) {}
    Statement& operator=(Statement&& other) noexcept;
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;
    ~Statement();

    // Binds never fail silently: the first failed bind (an index outside
    // 1..parameter count, a value above SQLite's length limit) is kept and
    // returned by the next step() or run(), which then does not execute.
    void bind(int index, int64_t value) {
        check_bind(sqlite3_bind_int64(stmt_, index, value), index);
    }
    void bind(int index, int value) { bind(index, int64_t{value}); }
    // NaN becomes NULL: SQLite stores NaN as NULL anyway, this makes it explicit.
    void bind(int index, double value);
    void bind(int index, std::string_view text);
    void bind(int index, const char* text) { bind(index, std::string_view(text)); }
    // The bytes must stay alive until the statement is stepped and reset.
    void bind_blob_static(int index, std::span<const uint8_t> bytes);
    void bind_null(int index) { check_bind(sqlite3_bind_null(stmt_, index), index); }
    template <class T>
    void bind(int index, const std::optional<T>& value) {
        if (value)
            bind(index, *value);
        else
            bind_null(index);
    }

    // Advance: true when a row is available, false when done.
    Result<bool> step();
    // Step a statement that returns no rows, then reset it for reuse.
    Status run();
    // Step once, then reset: column 0 of the first row as an integer, nullopt
    // when there is no row (the lookup of a get-or-create, a count).
    Result<std::optional<int64_t>> first_int();
    // Step through every row, calling on_row(*this) for each (it returns
    // void or a Status); the first failure, SQLite's or on_row's, ends it.
    template <class F>
    Status each_row(F&& on_row) {
        for (;;) {
            auto row = step();
            if (!row) return row.error();
            if (!*row) return {};
            if constexpr (std::is_void_v<std::invoke_result_t<F&, Statement&>>)
                on_row(*this);
            else
                REACHDB_TRY(on_row(*this));
        }
    }
    // Ready to bind and step again; forgets a failed bind. (sqlite3_reset's
    // result repeats the last step's error, which step() already returned.)
    void reset() {
        sqlite3_reset(stmt_);
        sqlite3_clear_bindings(stmt_);
        bind_rc_ = SQLITE_OK;
    }
    // SQLite's extended result code of the last failed step, SQLITE_OK if none:
    // callers that expect a constraint (a job item done twice) tell it apart.
    int last_error_code() const { return step_rc_; }

    bool is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
    int64_t column_int(int col) const { return sqlite3_column_int64(stmt_, col); }
    // NULL reads back as NaN (the "not measured" value of MotionMetrics).
    double column_double(int col) const;
    std::optional<int64_t> column_optional_int(int col) const;
    std::string column_text(int col) const;
    std::span<const uint8_t> column_blob(int col) const;
    std::string_view sql() const { return sqlite3_sql(stmt_); }
    sqlite3_stmt* handle() const { return stmt_; }

  private:
    friend class Connection;
    Statement(sqlite3_stmt* stmt, sqlite3* conn) : stmt_(stmt), conn_(conn) {}
    void check_bind(int rc, int index) {
        if (rc == SQLITE_OK || bind_rc_ != SQLITE_OK) return;
        bind_rc_ = rc;
        bind_index_ = index;
    }
    sqlite3_stmt* stmt_ = nullptr;
    sqlite3* conn_ = nullptr;
    int bind_rc_ = SQLITE_OK;  // first failed bind since the last reset, and its index
    int bind_index_ = 0;
    int step_rc_ = SQLITE_OK;
};

// An Error for SQLite result code rc, its kind from the code: BUSY and LOCKED
// are kBusy, CORRUPT and NOTADB kCorrupt, FULL, IOERR, CANTOPEN and READONLY
// kIo, everything else (constraints, misuse, too big) kInvalidInput.
Error sqlite_error(int rc, std::string message);

}  // namespace reachdb::db
