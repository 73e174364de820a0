#include "db/frame_blob.hpp"

#include <bit>
#include <catch2/catch.hpp>
#include <cstring>
#include <limits>
#include <random>

using namespace reachdb;
using namespace reachdb::db;

TEST_CASE("frame BLOB round trip is bit-identical", "[db][frame_blob]") {
    std::mt19937 rng(7);
    std::vector<float> values(5 * 91);
    // Any bit pattern (NaN payloads, denormals, -0, infinities) must come back unchanged.
    for (auto& v : values) v = std::bit_cast<float>(static_cast<uint32_t>(rng()));
    values[0] = -0.0f;
    values[1] = std::numeric_limits<float>::denorm_min();
    const auto blob = encode_frame_blob(values, 91);
    REQUIRE(blob.size() == kFrameBlobHeaderBytes + values.size() * 4);
    auto header = read_frame_blob_header(blob);
    REQUIRE(header.ok());
    CHECK(header->dims == 91);
    CHECK(header->frame_count == 5);
    CHECK(header->version == kFrameBlobVersion);
    auto back = decode_frame_blob(blob);
    REQUIRE(back.ok());
    REQUIRE(back->size() == values.size());
    CHECK(std::memcmp(back->data(), values.data(), values.size() * 4) == 0);
}

TEST_CASE("frame BLOB layout is little-endian with the documented header", "[db][frame_blob]") {
    const std::vector<float> values = {1.0f, -2.5f};
    const auto blob = encode_frame_blob(values, 2);
    const std::vector<uint8_t> expected = {
        'R',  'F',  'R',  'M',  1, 0, 2, 0, 1, 0, 0, 0,  // magic, version 1, dims 2, 1 frame
        0x00, 0x00, 0x80, 0x3f,                          // 1.0f
        0x00, 0x00, 0x20, 0xc0,                          // -2.5f
    };
    CHECK(blob == expected);
}

TEST_CASE("pose frames round trip; zero frames is valid", "[db][frame_blob]") {
    std::vector<PoseVector> frames(3);
    for (size_t f = 0; f < frames.size(); ++f)
        for (int i = 0; i < kPoseDims; ++i)
            frames[f][i] = static_cast<float>(f * 1000 + i) * 0.001f;
    auto back = decode_pose_frames(encode_pose_frames(frames));
    REQUIRE(back.ok());
    CHECK(*back == frames);
    auto empty = decode_pose_frames(encode_pose_frames({}));
    REQUIRE(empty.ok());
    CHECK(empty->empty());
}

TEST_CASE("malformed frame BLOBs are clear errors", "[db][frame_blob]") {
    std::vector<float> values(2 * 91, 0.5f);
    auto blob = encode_frame_blob(values, 91);

    SECTION("shorter than the header") {
        auto r = read_frame_blob_header(std::span(blob).first(5));
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("shorter than its 12-byte header"));
    }
    SECTION("truncated values") {
        blob.pop_back();
        auto r = decode_frame_blob(blob);
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("does not match its header"));
    }
    SECTION("extra bytes") {
        blob.push_back(0);
        CHECK_FALSE(decode_frame_blob(blob).ok());
    }
    SECTION("wrong magic") {
        blob[0] = 'X';
        auto r = decode_frame_blob(blob);
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("magic"));
    }
    SECTION("unknown version") {
        blob[4] = 9;
        auto r = decode_frame_blob(blob);
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("layout version 9 is unknown"));
    }
    SECTION("a frame count that overflows the size") {
        blob[11] = 0xff;
        CHECK_FALSE(decode_frame_blob(blob).ok());
    }
    SECTION("wrong dims for a pose") {
        auto r = decode_pose_frames(encode_frame_blob(values, 2));
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("a pose needs 91"));
    }
}
