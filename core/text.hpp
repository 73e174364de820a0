#pragma once
// String building for messages (GCC 12 has no std::format), and user or file
// text made safe to print.
#include <cstdio>
#include <sstream>
#include <string>
#include <string_view>

namespace reachdb {

template <class... Parts>
std::string cat(const Parts&... parts) {
    std::ostringstream out;
    (out << ... << parts);
    return out.str();
}

// Text from a user or a file as a terminal may show it: control characters
// (C0, DEL, and C1 as UTF-8, U+0080..U+009F) become \xHH, so a joint named
// with ESC sequences cannot move the cursor or recolour the terminal. Other
// bytes, UTF-8 included, are kept.
inline std::string printable(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    auto escape = [&out](unsigned char c) {
        char hex[5];
        std::snprintf(hex, sizeof hex, "\\x%02x", c);
        out += hex;
    };
    for (size_t i = 0; i < text.size(); ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        const auto next = i + 1 < text.size() ? static_cast<unsigned char>(text[i + 1]) : 0;
        if (c < 0x20 || c == 0x7f) {
            escape(c);
        } else if (c == 0xc2 && next >= 0x80 && next <= 0x9f) {
            escape(c);
            escape(next);
            ++i;
        } else {
            out += static_cast<char>(c);
        }
    }
    return out;
}

// 'text', printable: how a message quotes a name, a path or a token.
inline std::string quote(std::string_view text) { return "'" + printable(text) + "'"; }

}  // namespace reachdb
