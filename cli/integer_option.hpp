#pragma once
// 64-bit integer options checked on their text, before CLI11 converts them:
// CLI11 2.1 clamps a value beyond the 64-bit range (--seed
// 99999999999999999999 becomes 9223372036854775807) without a word.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <limits>
#include <string>

namespace reachdb::cli {

// Accepts a whole number in [min, max]; anything else (overflow included) is
// refused as "<text> is invalid: valid is <valid>", <valid> defaulting to
// "MIN to MAX". CLI11 puts the option's name in front.
CLI::Validator int64_in(std::int64_t min, std::int64_t max, std::string valid = {});

// Seeds are stored in an SQLite INTEGER (signed 64 bits): any int64 >= 0.
inline CLI::Validator seed_value() { return int64_in(0, std::numeric_limits<std::int64_t>::max()); }

}  // namespace reachdb::cli
