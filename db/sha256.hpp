#pragma once
// SHA-256 (FIPS 180-4) of a byte string, as 64 lowercase hex digits: the
// checksum of model weight files and imported clips.
#include <span>
#include <string>
#include <string_view>

namespace reachdb::db {

std::string sha256_hex(std::span<const unsigned char> bytes);
std::string sha256_hex(std::string_view bytes);

}  // namespace reachdb::db
