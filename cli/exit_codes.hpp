#pragma once
// The process exit code of each outcome, in one place (README.md, "Exit codes").
#include "core/result.hpp"

namespace reachdb::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitProblemsFound = 1;  // `reachdb check` ran and found problems
inline constexpr int kExitInternal = 1;       // a bug: an exception no command expected
inline constexpr int kExitBadInput = 2;       // the user must change what they pass
inline constexpr int kExitIo = 3;             // the environment refused: disk full, permissions
inline constexpr int kExitBusy = 4;           // another writer or the same job: try again later

inline int exit_code(ErrorKind kind) {
    switch (kind) {
        case ErrorKind::kInvalidInput:
        case ErrorKind::kCorrupt:
        case ErrorKind::kUnsupported:
            return kExitBadInput;
        case ErrorKind::kIo:
            return kExitIo;
        case ErrorKind::kBusy:
            return kExitBusy;
    }
    return kExitInternal;
}

}  // namespace reachdb::cli
