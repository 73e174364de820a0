#include "cli/shard_option.hpp"

#include "cli/command_failed.hpp"
#include "core/text.hpp"

namespace reachdb::cli {

std::string Shard::text() const { return cat(index, "/", count); }

Shard parse_shard(const std::string& text) {
    auto invalid = [&text] {
        fail(Error{
            cat("--shard '", text, "' is invalid: valid is K/N with 0 <= K < N <= ", kMaxShards)});
    };
    // Digits only, at most 7 (kMaxShards has 7): no sign, no overflow in stoull.
    auto number = [&](const std::string& digits) {
        if (digits.empty() || digits.size() > 7 ||
            digits.find_first_not_of("0123456789") != std::string::npos)
            invalid();
        return std::stoull(digits);
    };
    const size_t slash = text.find('/');
    if (slash == std::string::npos) invalid();
    Shard s;
    s.index = number(text.substr(0, slash));
    s.count = number(text.substr(slash + 1));
    if (s.count < 1 || s.count > kMaxShards || s.index >= s.count) invalid();
    return s;
}

}  // namespace reachdb::cli
