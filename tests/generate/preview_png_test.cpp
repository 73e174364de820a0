// The preview strip lives in exporters/ (core knows no files); tested here
// beside the generator that feeds it.
#include "exporters/preview_png.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/generate/reach_generator.hpp"
#include "core/generate/reach_sampler.hpp"

using namespace reachdb;

TEST_CASE("a keyframe strip is written as a PNG file", "[exporters][preview]") {
    std::vector<Motion> motions;
    for (std::uint64_t i = 0; motions.size() < 2 && i < 20; ++i) {
        const auto out = generate_reach(sample_reach(2, i), {}, i);
        REQUIRE(out.ok());
        if (out->accepted()) motions.push_back(out->motion());
    }
    REQUIRE(motions.size() == 2);
    const auto path = std::filesystem::temp_directory_path() / "reachdb_preview_test.png";
    REQUIRE(write_keyframe_strip_png(path, motions).ok());
    std::ifstream in(path, std::ios::binary);
    char magic[8] = {};
    in.read(magic, 8);
    CHECK(std::string(magic + 1, 3) == "PNG");
    std::filesystem::remove(path);
}

TEST_CASE("bad strip requests are errors", "[exporters][preview]") {
    CHECK_FALSE(write_keyframe_strip_png("unused.png", std::vector<Motion>{}).ok());
    StripOptions o;
    o.keyframes = {11};
    REQUIRE_FALSE(o.validate().ok());
    CHECK_THAT(o.validate().error().message, Catch::Contains("strip keyframe 11 is out of range"));
}
