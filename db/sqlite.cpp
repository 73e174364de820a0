#include "db/sqlite.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/text.hpp"

namespace reachdb::db {

namespace {
// Debian's SQLite is built with SQLITE_USE_URI: a name beginning "file:" would
// be read as a URI. "./" in front keeps it a file name.
std::string literal_name(const std::string& path) {
    return path.rfind("file:", 0) == 0 ? "./" + path : path;
}

// file:<absolute path, percent-encoded>?immutable=1 (RFC 3986 unreserved
// characters and '/' stay as they are).
std::string immutable_uri(const std::string& path) {
    std::error_code ec;
    const std::string abs = std::filesystem::absolute(path, ec).string();
    std::string uri = "file:";
    for (unsigned char c : ec ? path : abs) {
        if (std::isalnum(c) || c == '/' || c == '-' || c == '.' || c == '_' || c == '~') {
            uri += static_cast<char>(c);
        } else {
            char hex[4];
            std::snprintf(hex, sizeof hex, "%%%02X", c);
            uri += hex;
        }
    }
    return uri + "?immutable=1";
}

// SQLite's extended message for a failure on a connection.
std::string message_of(sqlite3* db, int rc) {
    if (db) return sqlite3_errmsg(db);
    return sqlite3_errstr(rc);
}
}  // namespace

Error sqlite_error(int rc, std::string message) {
    switch (rc & 0xff) {
        case SQLITE_BUSY:
        case SQLITE_LOCKED:
            return busy_error(std::move(message));
        case SQLITE_CORRUPT:
        case SQLITE_NOTADB:
            return corrupt_error(std::move(message));
        case SQLITE_FULL:
        case SQLITE_IOERR:
        case SQLITE_CANTOPEN:
        case SQLITE_READONLY:
            return io_error(std::move(message));
        default:
            return Error{std::move(message)};
    }
}

Result<Connection> Connection::open(const std::string& path, Mode mode) {
    int flags = SQLITE_OPEN_NOMUTEX;
    std::string name = literal_name(path);
    switch (mode) {
        case Mode::kReadOnly:
            flags |= SQLITE_OPEN_READONLY;
            break;
        case Mode::kImmutable:
            flags |= SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
            name = immutable_uri(path);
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
    const int rc = sqlite3_open_v2(name.c_str(), &c.db_, flags, nullptr);
    if (rc != SQLITE_OK)
        return sqlite_error(rc, cat("cannot open library '", path, "': ", message_of(c.db_, rc)));
    REACHDB_TRY(c.check(sqlite3_extended_result_codes(c.db_, 1), "extended result codes"));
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

Status Connection::check(int rc, std::string_view what) const {
    if (rc == SQLITE_OK) return {};
    return sqlite_error(rc, cat("library '", path_, "': ", what, ": ", message_of(db_, rc)));
}

Status Connection::exec(std::string_view sql) {
    const std::string text(sql);
    char* msg = nullptr;
    const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &msg);
    if (rc != SQLITE_OK) {
        std::string m = msg ? msg : sqlite3_errstr(rc);
        sqlite3_free(msg);
        const auto first_line = text.substr(0, text.find('\n'));
        return sqlite_error(
            rc, cat("library '", path_, "': ", m, " (in: ", first_line.substr(0, 80), ")"));
    }
    return {};
}

Result<Statement> Connection::prepare(std::string_view sql) {
    sqlite3_stmt* stmt = nullptr;
    const int rc = sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()),
                                      SQLITE_PREPARE_PERSISTENT, &stmt, nullptr);
    if (rc != SQLITE_OK) {
        sqlite3_finalize(stmt);
        return sqlite_error(rc, cat("library '", path_, "': ", sqlite3_errmsg(db_),
                                    " (in: ", sql.substr(0, 80), ")"));
    }
    return Statement(stmt, db_);
}

Result<int64_t> Connection::query_int(std::string_view sql) {
    REACHDB_ASSIGN_OR_RETURN(Statement stmt, prepare(sql));
    REACHDB_ASSIGN_OR_RETURN(const bool row, stmt.step());
    if (!row) return Error{cat("library '", path_, "': no result from ", sql)};
    return stmt.column_int(0);
}

Statement& Statement::operator=(Statement&& other) noexcept {
    if (this != &other) {
        sqlite3_finalize(stmt_);
        stmt_ = std::exchange(other.stmt_, nullptr);
        conn_ = other.conn_;
        bind_rc_ = other.bind_rc_;
        bind_index_ = other.bind_index_;
        step_rc_ = other.step_rc_;
    }
    return *this;
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::bind(int index, double value) {
    if (std::isnan(value))
        bind_null(index);
    else
        check_bind(sqlite3_bind_double(stmt_, index, value), index);
}

void Statement::bind(int index, std::string_view text) {
    check_bind(
        sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8),
        index);
}

void Statement::bind_blob_static(int index, std::span<const uint8_t> bytes) {
    check_bind(sqlite3_bind_blob64(stmt_, index, bytes.data(), bytes.size(), SQLITE_STATIC), index);
}

Result<bool> Statement::step() {
    const char* file = sqlite3_db_filename(conn_, "main");
    const std::string library = cat("library '", file ? file : "", "': ");
    step_rc_ = bind_rc_;
    if (bind_rc_ != SQLITE_OK)
        return sqlite_error(bind_rc_,
                            cat(library, "cannot bind parameter ", bind_index_, ": ",
                                sqlite3_errstr(bind_rc_), " (in: ", sql().substr(0, 80), ")"));
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    step_rc_ = sqlite3_extended_errcode(conn_);
    std::string msg = sqlite3_errmsg(conn_);
    sqlite3_reset(stmt_);
    if ((rc & 0xff) == SQLITE_BUSY)
        msg += " (another writer holds the library; it waited for the busy timeout)";
    return sqlite_error(rc, cat(library, msg));
}

Status Statement::run() {
    auto r = step();
    reset();
    if (!r) return r.error();
    return {};
}

Result<std::optional<int64_t>> Statement::first_int() {
    auto row = step();
    std::optional<int64_t> value;
    if (row.ok() && *row) value = column_int(0);
    reset();
    if (!row) return std::move(row).error();
    return value;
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
