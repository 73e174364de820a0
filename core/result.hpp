#pragma once
// Error values for expected failures (bad input, I/O). Misuse that breaks an
// invariant is an assert; everything a user can cause is a Result.
#include <string>
#include <utility>
#include <variant>

namespace reachdb {

struct Error {
    std::string message;  // one line: the bad value and what is valid
};

template <class T>
class [[nodiscard]] Result {
  public:
    Result(T value) : v_(std::move(value)) {}
    Result(Error error) : v_(std::move(error)) {}

    bool ok() const { return std::holds_alternative<T>(v_); }
    explicit operator bool() const { return ok(); }
    const T& value() const& { return std::get<T>(v_); }
    T& value() & { return std::get<T>(v_); }
    T&& value() && { return std::get<T>(std::move(v_)); }
    const T& operator*() const& { return value(); }
    T& operator*() & { return value(); }
    const T* operator->() const { return &value(); }
    T* operator->() { return &value(); }
    const Error& error() const { return std::get<Error>(v_); }

  private:
    std::variant<T, Error> v_;
};

// A Result without a value.
class [[nodiscard]] Status {
  public:
    Status() = default;
    Status(Error error) : error_(std::move(error.message)), failed_(true) {}
    static Status success() { return {}; }

    bool ok() const { return !failed_; }
    explicit operator bool() const { return ok(); }
    Error error() const { return {error_}; }

  private:
    std::string error_;
    bool failed_ = false;
};

}  // namespace reachdb

// Return the error of a failed Result or Status from the enclosing function.
#define REACHDB_TRY(expr)                                                                \
    do {                                                                                 \
        if (auto reachdb_try_ = (expr); !reachdb_try_.ok()) return reachdb_try_.error(); \
    } while (0)
