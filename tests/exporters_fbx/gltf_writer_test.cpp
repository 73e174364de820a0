#include "exporters/gltf_writer.hpp"

#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/forward_kinematics.hpp"
#include "core/postures.hpp"
#include "exporters/body_mesh.hpp"
#include "tests/exporters_fbx/assimp_sampling.hpp"
#include "tests/exporters_fbx/scratch_file.hpp"
#include "tests/exporters_fbx/test_clip.hpp"

using namespace reachdb;

namespace {
constexpr double kInteropToleranceM = 1e-3;  // the interop tolerance

nlohmann::json json_chunk(const std::string& glb) {
    std::uint32_t length;
    std::memcpy(&length, glb.data() + 12, 4);
    return nlohmann::json::parse(glb.substr(20, length));
}
}  // namespace

TEST_CASE("the glb has the GLB header, a skin and one animation", "[exporters][gltf]") {
    const Skeleton s = *make_skeleton(1.75);
    const auto frames = test::make_test_clip(s, 12, 3);
    const std::string glb = *encode_glb(s, frames, 24);
    CHECK(glb.substr(0, 4) == "glTF");
    std::uint32_t version, length;
    std::memcpy(&version, glb.data() + 4, 4);
    std::memcpy(&length, glb.data() + 8, 4);
    CHECK(version == 2);
    CHECK(length == glb.size());
    CHECK(glb.size() % 4 == 0);
    const auto doc = json_chunk(glb);
    CHECK(doc["nodes"].size() == kJointCount + 1);
    CHECK(doc["skins"][0]["joints"].size() == kJointCount);
    REQUIRE(doc["animations"].size() == 1);
    CHECK(doc["animations"][0]["channels"].size() ==
          kJointCount + 1);  // rotations + hips translation
    const auto& input = doc["accessors"][doc["animations"][0]["samplers"][0]["input"].get<int>()];
    CHECK(input["count"] == 12);
    CHECK(input["max"][0].get<double>() == Approx(11.0 / 24));
}

TEST_CASE("Assimp reads the glb with reachdb's joint positions", "[exporters][gltf][interop]") {
    const Skeleton s = *make_skeleton(1.92);
    const auto frames = test::make_test_clip(s, 25, 11);
    for (bool root_joint : {false, true}) {
        GltfOptions options;
        options.with_root_joint = root_joint;
        const test::ScratchFile scratch(root_joint ? "root.glb" : "plain.glb");
        const auto& path = scratch.path();
        REQUIRE(write_glb(path, s, frames, 30, options).ok());
        const auto clip = test::read_with_assimp(path, static_cast<int>(frames.size()), 30);
        REQUIRE(clip.ok());
        CHECK(clip->animation_count == 1);
        CHECK(clip->duration_s == Approx(24.0 / 30).epsilon(1e-4));
        double worst = 0;
        for (std::size_t f = 0; f < frames.size(); ++f) {
            const WorldPose world = forward_kinematics(s, frames[f]);
            for (int j = 0; j < kJointCount; ++j)
                worst = std::max(
                    worst, (clip->frames[f].at(std::string(kJointNames[j])) - world.position_ws[j])
                               .norm());
        }
        INFO("root joint " << root_joint << ": worst joint error " << worst << " m");
        CHECK(worst < kInteropToleranceM);
    }
}

TEST_CASE("the glb body is the capsule mesh skinned to the rig", "[exporters][gltf][interop]") {
    const Skeleton s = *make_skeleton(1.70);
    const auto frames = test::make_test_clip(s, 10, 5);
    GltfOptions options;
    options.with_mesh = true;
    options.with_root_joint = true;  // as the unreal preset writes it
    const std::string glb = *encode_glb(s, frames, 30, options);
    const auto doc = json_chunk(glb);
    REQUIRE(doc["meshes"].size() == 1);
    const auto& attributes = doc["meshes"][0]["primitives"][0]["attributes"];
    const auto count = [&](const char* name) {
        return doc["accessors"][attributes[name].get<int>()]["count"].get<std::size_t>();
    };
    CHECK(count("POSITION") == make_body_mesh(s).vertex_ws.size());
    CHECK(count("JOINTS_0") == count("POSITION"));
    CHECK(count("WEIGHTS_0") == count("POSITION"));
    // A skinned mesh node is a scene root without a transform.
    const int body = doc["scenes"][0]["nodes"].back().get<int>();
    CHECK(doc["nodes"][body]["name"] == "Body");
    CHECK(doc["nodes"][body]["skin"] == 0);
    CHECK_FALSE(doc["nodes"][body].contains("translation"));
    const test::ScratchFile scratch("body.glb");
    REQUIRE(write_glb(scratch.path(), s, frames, 30, options).ok());
    const auto clip = test::read_with_assimp(scratch.path(), static_cast<int>(frames.size()), 30);
    REQUIRE(clip.ok());
    CHECK(clip->mesh_count == 1);
    CHECK(clip->bone_count == kJointCount + 1);
}

TEST_CASE("bad glTF clips are refused with the reason", "[exporters][gltf]") {
    const Skeleton s = *make_skeleton(1.75);
    const std::vector<Pose> one{rest_pose(s)};
    const auto fps = encode_glb(s, one, 0);
    REQUIRE_FALSE(fps.ok());
    CHECK_THAT(fps.error().message, Catch::Contains("frame rate 0"));
    const auto empty = encode_glb(s, {}, 30);
    REQUIRE_FALSE(empty.ok());
    CHECK_THAT(empty.error().message, Catch::Contains("0 frames"));
    GltfOptions options;
    options.clip_name = "";
    CHECK_FALSE(encode_glb(s, one, 30, options).ok());
}
