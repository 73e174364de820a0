#include "core/utf8.hpp"

#include <catch2/catch.hpp>
#include <string>

using namespace reachdb;

TEST_CASE("valid UTF-8 passes, every other byte is found", "[core][utf8]") {
    CHECK_FALSE(invalid_utf8_offset("Hips").has_value());
    CHECK_FALSE(invalid_utf8_offset("gehen-\xc3\xa4-\xe6\xad\xa5-\xf0\x9f\x99\x82").has_value());
    CHECK_FALSE(invalid_utf8_offset("").has_value());
    // Offset of the first bad byte: a lone continuation, a truncated sequence,
    // an overlong form, a surrogate, above U+10FFFF, 0xff.
    CHECK(invalid_utf8_offset("ab\x80") == 2u);
    CHECK(invalid_utf8_offset("ab\xc3") == 2u);
    CHECK(invalid_utf8_offset("\xc0\xaf") == 0u);
    CHECK(invalid_utf8_offset("\xe0\x80\xaf") == 0u);
    CHECK(invalid_utf8_offset("x\xed\xa0\x80") == 1u);
    CHECK(invalid_utf8_offset("\xf4\x90\x80\x80") == 0u);
    CHECK(invalid_utf8_offset("lib\xff.db") == 3u);
}

TEST_CASE("invalid bytes are escaped in messages, valid ones kept", "[core][utf8]") {
    CHECK(escape_invalid_utf8("Spine\xff\xc3\xa4") == "Spine\\xff\xc3\xa4");
    const Status s = check_utf8("joint name", "Spine\xff");
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().kind == ErrorKind::kInvalidInput);
    CHECK(s.error().message ==
          "joint name 'Spine\\xff' is not valid UTF-8 (byte 0xff at offset 5): valid are UTF-8 "
          "names and paths");
    CHECK(check_utf8("tag", "walk").ok());
}
