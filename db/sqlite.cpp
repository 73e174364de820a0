#include "db/sqlite.hpp"

#include <cmath>

#include "core/text.hpp"

namespace reachdb::db {

namespace {
// SQLite's extended message for a failure on a connection.
std::string message_of(sqlite3* db, int rc) {
    if (db) return sqlite3_errmsg(db);
    return sqlite3_errstr(rc);
}
}  // namespace

Result<Connection> Connection::open(const std::string& path, Mode mode) {
    int flags = SQLITE_OPEN_NOMUTEX;
    switch (mode) {
        case Mode::kReadOnly:
            flags |= SQLITE_OPEN_READONLY;
            break;
        case Mode::kReadWrite:
            flags |= SQLITE_OPEN_READWRITE;
            break;
        case Mode::kReadWriteCreate:
            flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
            break;
    }
    Connection c;
    c.path_ = path;
    const int rc = sqlite3_open_v2(path.c_str(), &c.db_, flags, nullptr);
    if (rc != SQLITE_OK)
        return Error{cat("cannot open library '", path, "': ", message_of(c.db_, rc))};
    sqlite3_extended_result_codes(c.db_, 1);
    return c;
}

Connection& Connection::operator=(Connection&& other) noexcept {
    if (this != &other) {
        if (db_) sqlite3_close_v2(db_);
        db_ = std::exchange(other.db_, nullptr);
        path_ = std::move(other.path_);
    }
    return *this;
}

Connection::~Connection() {
    if (db_) sqlite3_close_v2(db_);
}

Error Connection::error(std::string_view what) const {
    return Error{cat("library '", path_, "': ", what, ": ", sqlite3_errmsg(db_))};
}

Status Connection::exec(std::string_view sql) {
    const std::string text(sql);
    char* msg = nullptr;
    const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &msg);
    if (rc != SQLITE_OK) {
        std::string m = msg ? msg : sqlite3_errstr(rc);
        sqlite3_free(msg);
        const auto first_line = text.substr(0, text.find('\n'));
        return Error{cat("library '", path_, "': ", m, " (in: ", first_line.substr(0, 80), ")")};
    }
    return {};
}

Result<Statement> Connection::prepare(std::string_view sql) {
    sqlite3_stmt* stmt = nullptr;
    const int rc = sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()),
                                      SQLITE_PREPARE_PERSISTENT, &stmt, nullptr);
    if (rc != SQLITE_OK) {
        sqlite3_finalize(stmt);
        return Error{
            cat("library '", path_, "': ", sqlite3_errmsg(db_), " (in: ", sql.substr(0, 80), ")")};
    }
    return Statement(stmt, db_);
}

Result<int64_t> Connection::query_int(std::string_view sql) {
    auto stmt = prepare(sql);
    if (!stmt) return stmt.error();
    auto row = stmt->step();
    if (!row) return row.error();
    if (!*row) return Error{cat("library '", path_, "': no result from ", sql)};
    return stmt->column_int(0);
}

Statement& Statement::operator=(Statement&& other) noexcept {
    if (this != &other) {
        sqlite3_finalize(stmt_);
        stmt_ = std::exchange(other.stmt_, nullptr);
        conn_ = other.conn_;
    }
    return *this;
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::bind(int index, double value) {
    if (std::isnan(value))
        sqlite3_bind_null(stmt_, index);
    else
        sqlite3_bind_double(stmt_, index, value);
}

void Statement::bind_blob_static(int index, std::span<const uint8_t> bytes) {
    sqlite3_bind_blob64(stmt_, index, bytes.data(), bytes.size(), SQLITE_STATIC);
}

Result<bool> Statement::step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    std::string msg = sqlite3_errmsg(conn_);
    const char* file = sqlite3_db_filename(conn_, "main");
    sqlite3_reset(stmt_);
    if ((rc & 0xff) == SQLITE_BUSY)
        msg += " (another writer holds the library; it waited for the busy timeout)";
    return Error{cat("library '", file ? file : "", "': ", msg)};
}

Status Statement::run() {
    auto r = step();
    reset();
    if (!r) return r.error();
    return {};
}

double Statement::column_double(int col) const {
    if (is_null(col)) return NAN;
    return sqlite3_column_double(stmt_, col);
}

std::optional<int64_t> Statement::column_optional_int(int col) const {
    if (is_null(col)) return std::nullopt;
    return column_int(col);
}

std::string Statement::column_text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    const int n = sqlite3_column_bytes(stmt_, col);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<size_t>(n))
             : std::string();
}

std::span<const uint8_t> Statement::column_blob(int col) const {
    const auto* p = static_cast<const uint8_t*>(sqlite3_column_blob(stmt_, col));
    const int n = sqlite3_column_bytes(stmt_, col);
    if (!p) return {};
    return {p, static_cast<size_t>(n)};
}

}  // namespace reachdb::db
