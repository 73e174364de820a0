#pragma once
// Durations in progress lines and ETAs of the long-running commands.
#include <cmath>
#include <string>

#include "core/text.hpp"

namespace reachdb::cli {

// "1h05m" from an hour on, else "3m07s"; "?" when unknown (negative or not finite).
inline std::string format_duration(double s) {
    if (!std::isfinite(s) || s < 0) return "?";
    const auto total = static_cast<long long>(s + 0.5);
    const long long minutes = (total / 60) % 60;
    if (total >= 3600) return cat(total / 3600, "h", minutes < 10 ? "0" : "", minutes, "m");
    return cat(total / 60, "m", total % 60 < 10 ? "0" : "", total % 60, "s");
}

}  // namespace reachdb::cli
