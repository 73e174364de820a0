#include "exporters/fbx_binary.hpp"

#include <catch2/catch.hpp>
#include <cstring>

using namespace reachdb;

namespace {
std::uint32_t u32_at(const std::string& bytes, std::size_t offset) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + offset, 4);
    return v;
}
constexpr std::size_t kHeaderSize = 27;  // 23 magic bytes + uint32 version
}  // namespace

TEST_CASE("the header is Kaydara's magic and the version", "[exporters][fbx_binary]") {
    const std::string bytes = *encode_fbx_binary({});
    REQUIRE(bytes.size() > kHeaderSize);
    CHECK(bytes.substr(0, 23) == std::string("Kaydara FBX Binary  \0\x1a\0", 23));
    CHECK(u32_at(bytes, 23) == 7400);
    // An empty document: the closing null record, then the footer.
    CHECK(bytes.substr(kHeaderSize, 13) == std::string(13, '\0'));
    CHECK(bytes.substr(bytes.size() - 16) ==
          std::string("\xf8\x5a\x8c\x6a\xde\xf5\xd9\x7e\xec\xe9\x0c\xe3\x75\x8f\x29\x0b", 16));
}

TEST_CASE("a node record holds its end offset, property count and lengths",
          "[exporters][fbx_binary]") {
    FbxNode node{"Ab", {std::int32_t{7}, std::string("xy")}, {}};
    const std::string bytes = *encode_fbx_binary({node});
    const std::size_t start = kHeaderSize;
    const std::size_t props_length =
        (1 + 4) + (1 + 4 + 2);  // I: code + int32; S: code + length + 2
    const std::size_t end =
        start + 13 + 2 + props_length;  // last sibling with properties: no null record
    CHECK(u32_at(bytes, start) == end);
    CHECK(u32_at(bytes, start + 4) == 2);
    CHECK(u32_at(bytes, start + 8) == props_length);
    CHECK(bytes[start + 12] == 2);
    CHECK(bytes.substr(start + 13, 2) == "Ab");
    CHECK(bytes[start + 15] == 'I');
    CHECK(u32_at(bytes, start + 16) == 7);
    CHECK(bytes[start + 20] == 'S');
    CHECK(u32_at(bytes, start + 21) == 2);
    CHECK(bytes.substr(start + 25, 2) == "xy");
}

TEST_CASE("children are closed by a null record and the parent's end offset covers them",
          "[exporters][fbx_binary]") {
    FbxNode parent{"P", {}, {}};
    parent.add("C", {true});
    const std::string bytes = *encode_fbx_binary({parent});
    const std::size_t child_start = kHeaderSize + 13 + 1;
    const std::size_t child_end = child_start + 13 + 1 + 2;  // 'C' + one byte
    CHECK(u32_at(bytes, child_start) == child_end);
    CHECK(bytes.substr(child_end, 13) == std::string(13, '\0'));
    CHECK(u32_at(bytes, kHeaderSize) == child_end + 13);
}

TEST_CASE("every property type has its code and payload size", "[exporters][fbx_binary]") {
    const std::vector<std::pair<FbxProperty, std::size_t>> cases = {
        {true, 1},
        {std::int16_t{1}, 2},
        {std::int32_t{1}, 4},
        {std::int64_t{1}, 8},
        {1.0f, 4},
        {1.0, 8},
        {std::string("abc"), 4 + 3},
        {FbxBytes{"abcd"}, 4 + 4},
        {std::vector<bool>{true, false}, 12 + 2},
        {std::vector<std::int32_t>{1, 2}, 12 + 8},
        {std::vector<std::int64_t>{1, 2}, 12 + 16},
        {std::vector<float>{1, 2, 3}, 12 + 12},
        {std::vector<double>{1}, 12 + 8},
    };
    const std::string codes = "CYILFDSRbilfd";
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const auto& [property, payload] = cases[i];
        CHECK(fbx_type_code(property) == codes[i]);
        const std::string bytes = *encode_fbx_binary({FbxNode{"N", {property}, {}}});
        CHECK(u32_at(bytes, kHeaderSize + 8) == 1 + payload);
    }
}

TEST_CASE("arrays are stored raw: count, encoding 0, byte length, values",
          "[exporters][fbx_binary]") {
    const std::string bytes =
        *encode_fbx_binary({FbxNode{"N", {std::vector<double>{0.5, -2}}, {}}});
    const std::size_t p = kHeaderSize + 13 + 1;
    CHECK(bytes[p] == 'd');
    CHECK(u32_at(bytes, p + 1) == 2);
    CHECK(u32_at(bytes, p + 5) == 0);
    CHECK(u32_at(bytes, p + 9) == 16);
    double second;
    std::memcpy(&second, bytes.data() + p + 13 + 8, 8);
    CHECK(second == -2);
}

TEST_CASE("the footer pads the file to 16 bytes before the version", "[exporters][fbx_binary]") {
    for (int n = 0; n < 16; ++n) {
        const std::string bytes = *encode_fbx_binary({FbxNode{"N", {std::string(n, 'x')}, {}}});
        // footer: id 16, zeros 4, padding, version 4, zeros 120, magic 16
        const std::size_t version_at = bytes.size() - 16 - 120 - 4;
        CHECK(version_at % 16 == 0);
        CHECK(u32_at(bytes, version_at) == 7400);
    }
}

TEST_CASE("bad trees are refused with the reason", "[exporters][fbx_binary]") {
    const auto long_name = encode_fbx_binary({FbxNode{std::string(256, 'n'), {}, {}}});
    REQUIRE_FALSE(long_name.ok());
    CHECK_THAT(long_name.error().message,
               Catch::Contains("256 bytes") && Catch::Contains("at most 255"));
    FbxNode parent{"P", {}, {}};
    parent.add("");
    const auto empty = encode_fbx_binary({parent});
    REQUIRE_FALSE(empty.ok());
    CHECK_THAT(empty.error().message, Catch::Contains("empty name"));
    const auto version = encode_fbx_binary({}, 7500);
    REQUIRE_FALSE(version.ok());
    CHECK_THAT(version.error().message, Catch::Contains("7500") && Catch::Contains("7000 to 7499"));
}
