// libFuzzer entry point for the BVH reader (built with REACHDB_FUZZ=ON and
// clang; replayed over tests/fuzz/corpus by CTest with any compiler).
// Whatever the bytes: no crash, no hang, an error that names its line, and
// what parses survives format -> parse unchanged in shape.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "exporters/bvh.hpp"

namespace {
void fail(const char* what, const std::string& detail) {
    std::fprintf(stderr, "bvh_fuzz: %s: %s\n", what, detail.c_str());
    std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const auto clip = reachdb::parse_bvh(text);
    if (!clip) {
        const std::string& m = clip.error().message;
        if (m.rfind("line ", 0) != 0) fail("error without a line", m);
        if (m.find('\n') != std::string::npos) fail("error of several lines", m);
        return 0;
    }
    const auto again = reachdb::parse_bvh(reachdb::format_bvh(*clip));
    if (!again) fail("formatted clip does not parse", again.error().message);
    if (again->joints.size() != clip->joints.size() ||
        again->frames.size() != clip->frames.size() ||
        again->channel_count() != clip->channel_count())
        fail("formatted clip changed shape", clip->joints.front().name);
    (void)reachdb::bvh_world_positions(*clip, -1);
    if (!clip->frames.empty()) {
        (void)reachdb::bvh_world_positions(*clip, 0);
        (void)reachdb::bvh_world_rotations(*clip, static_cast<int>(clip->frames.size()) - 1);
    }
    (void)reachdb::humanoid_poses(*clip);
    return 0;
}
