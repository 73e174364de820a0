#include "cli/integer_option.hpp"

#include <charconv>

#include "core/text.hpp"

namespace reachdb::cli {

CLI::Validator int64_in(std::int64_t min, std::int64_t max, std::string valid) {
    if (valid.empty()) valid = cat(min, " to ", max);
    return CLI::Validator(
        [min, max, valid](std::string& text) -> std::string {
            std::int64_t v = 0;
            const char* end = text.data() + text.size();
            const auto [at, ec] = std::from_chars(text.data(), end, v);
            if (ec == std::errc() && at == end && v >= min && v <= max) return {};
            return cat(text, " is invalid: valid is ", valid);
        },
        cat("INT in ", min, "..", max));
}

}  // namespace reachdb::cli
