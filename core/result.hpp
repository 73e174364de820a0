#pragma once
// Error values for expected failures (bad input, I/O, a corrupt or busy
// file). Misuse that breaks an invariant is an assert; everything a user can
// cause is a Result. Callers and tests branch on Error::kind, never on the
// wording; cli/exit_codes.hpp maps each kind to the process exit code.
#include <cassert>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace reachdb {

enum class ErrorKind {
    kInvalidInput,  // a value, option or request outside what is valid
    kIo,            // the file system refused: missing file, permissions, disk full
    kCorrupt,       // a file or library that is not what it claims (bad magic, failed check)
    kBusy,          // another writer holds the library or runs the same job
    kUnsupported,   // valid but not handled here (a newer format version, a skeleton an exporter
                    // cannot take)
};

std::string_view error_kind_name(ErrorKind kind);

struct Error {
    std::string message;  // one line: the bad value and what is valid
    ErrorKind kind = ErrorKind::kInvalidInput;
};

inline Error io_error(std::string message) { return {std::move(message), ErrorKind::kIo}; }
inline Error corrupt_error(std::string message) {
    return {std::move(message), ErrorKind::kCorrupt};
}
inline Error busy_error(std::string message) { return {std::move(message), ErrorKind::kBusy}; }
inline Error unsupported_error(std::string message) {
    return {std::move(message), ErrorKind::kUnsupported};
}

namespace detail {
// Taking the value of a failed Result is a bug in the caller: say which error
// was ignored instead of throwing bad_variant_access.
[[noreturn]] inline void value_of_failed_result(const Error& error) {
    std::fprintf(stderr, "reachdb: internal error: value of a failed Result taken (%s: %s)\n",
                 std::string(error_kind_name(error.kind)).c_str(), error.message.c_str());
    std::abort();
}
}  // namespace detail

template <class T>
class [[nodiscard]] Result {
  public:
    Result(T value) : v_(std::move(value)) {}
    Result(Error error) : v_(std::move(error)) {}

    bool ok() const { return std::holds_alternative<T>(v_); }
    explicit operator bool() const { return ok(); }
    const T& value() const& {
        check();
        return *std::get_if<T>(&v_);
    }
    T& value() & {
        check();
        return *std::get_if<T>(&v_);
    }
    T&& value() && {
        check();
        return std::move(*std::get_if<T>(&v_));
    }
    const T& operator*() const& { return value(); }
    T& operator*() & { return value(); }
    T&& operator*() && { return std::move(*this).value(); }
    const T* operator->() const { return &value(); }
    T* operator->() { return &value(); }
    const Error& error() const& {
        assert(!ok() && "error() of a successful Result");
        return *std::get_if<Error>(&v_);
    }
    Error&& error() && {
        assert(!ok() && "error() of a successful Result");
        return std::move(*std::get_if<Error>(&v_));
    }

  private:
    void check() const {
        if (const Error* e = std::get_if<Error>(&v_)) detail::value_of_failed_result(*e);
    }
    std::variant<T, Error> v_;
};

// A Result without a value.
class [[nodiscard]] Status {
  public:
    Status() = default;
    Status(Error error) : error_(std::move(error)), failed_(true) {}
    static Status success() { return {}; }

    bool ok() const { return !failed_; }
    explicit operator bool() const { return ok(); }
    const Error& error() const& {
        assert(failed_ && "error() of a successful Status");
        return error_;
    }
    Error&& error() && {
        assert(failed_ && "error() of a successful Status");
        return std::move(error_);
    }

  private:
    Error error_;
    bool failed_ = false;
};

inline std::string_view error_kind_name(ErrorKind kind) {
    switch (kind) {
        case ErrorKind::kInvalidInput:
            return "invalid input";
        case ErrorKind::kIo:
            return "I/O";
        case ErrorKind::kCorrupt:
            return "corrupt";
        case ErrorKind::kBusy:
            return "busy";
        case ErrorKind::kUnsupported:
            return "unsupported";
    }
    return "unknown";
}

}  // namespace reachdb

#define REACHDB_CONCAT_INNER_(a, b) a##b
#define REACHDB_CONCAT_(a, b) REACHDB_CONCAT_INNER_(a, b)

// Return the error of a failed Result or Status from the enclosing function.
// Binds by reference: a named Result is not copied.
#define REACHDB_TRY(expr)                                                      \
    do {                                                                       \
        if (auto&& reachdb_try_ = (expr); !reachdb_try_.ok())                  \
            return std::forward<decltype(reachdb_try_)>(reachdb_try_).error(); \
    } while (0)

// `REACHDB_ASSIGN_OR_RETURN(auto x, make_x());` declares (or assigns) x from
// the value of a successful Result, or returns its error. The value is moved
// out, so pass a call, not a named Result that is used again.
#define REACHDB_ASSIGN_OR_RETURN(lhs, expr) \
    REACHDB_ASSIGN_OR_RETURN_IMPL_(REACHDB_CONCAT_(reachdb_assign_, __COUNTER__), lhs, expr)
#define REACHDB_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
    auto&& tmp = (expr);                               \
    if (!tmp.ok()) return std::move(tmp).error();      \
    lhs = std::move(tmp).value()
