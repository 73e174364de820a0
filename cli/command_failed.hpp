#pragma once
// The one way a command stops on an error: the Error of a failed Result,
// thrown to main, which prints "reachdb: <message>" and exits with the code
// of its kind (cli/exit_codes.hpp).
#include <exception>
#include <string>
#include <utility>

#include "core/result.hpp"

namespace reachdb::cli {

struct CommandFailed : std::exception {
    explicit CommandFailed(Error e) : error(std::move(e)) {}
    const char* what() const noexcept override { return error.message.c_str(); }
    Error error;
};

// Stop the command with this error (bad input unless the Error says otherwise).
[[noreturn]] inline void fail(Error error) { throw CommandFailed(std::move(error)); }

// The value of a successful Result, or stop the command with its error.
template <class T>
T unwrap(Result<T> result) {
    if (!result.ok()) fail(std::move(result).error());
    return std::move(result).value();
}

// Stop the command with the error of a failed Status.
inline void check(Status status) {
    if (!status.ok()) fail(std::move(status).error());
}

}  // namespace reachdb::cli
