#pragma once
// UTF-8 validity of names and paths: JSON (info --json, manifests, glTF)
// holds only UTF-8, so a name with another byte is refused where it enters
// (the command line, an imported file) and replaced where it is written.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "core/result.hpp"

namespace reachdb {

// The offset of the first byte that does not start or continue a valid UTF-8
// sequence (RFC 3629: no overlong forms, surrogates or values above U+10FFFF),
// nullopt when the whole text is valid.
std::optional<std::size_t> invalid_utf8_offset(std::string_view text);

// The text with each invalid byte written as \xHH, printable in a message.
std::string escape_invalid_utf8(std::string_view text);

// Ok for valid UTF-8, otherwise kInvalidInput naming the value (as `what`
// 'value') and its first invalid byte.
Status check_utf8(std::string_view what, std::string_view text);

}  // namespace reachdb
