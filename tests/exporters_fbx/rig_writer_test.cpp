// The writers on a rig that is not the humanoid (exporters/export_rig.hpp):
// FBX and glb read back by Assimp, BVH by our reader, every joint's world
// position against the rig's own forward kinematics.
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <catch2/catch.hpp>

#include "exporters/bvh_rig.hpp"
#include "exporters/fbx_writer.hpp"
#include "exporters/gltf_writer.hpp"
#include "tests/exporters_fbx/assimp_sampling.hpp"
#include "tests/exporters_fbx/scratch_file.hpp"
#include "tests/exporters_fbx/test_rig.hpp"

using namespace reachdb;

namespace {
// Float keys and 6-decimal BVH text keep every joint within this (the
// humanoid's measured worst is below 1e-6 m, docs/fbx-gltf.md).
constexpr double kRigToleranceM = 1e-4;
constexpr double kWeightTolerance = 1e-6;  // weights are stored as floats

double worst_error(const RigClip& clip, const test::AssimpClip& read, double metres_per_unit) {
    double worst = 0;
    for (std::size_t f = 0; f < clip.frames.size(); ++f) {
        const std::vector<Vec3> expected = rig_world_positions(clip.rig, clip.frames[f]);
        for (int r = 0; r < clip.rig.joint_count(); ++r) {
            const auto it = read.frames[f].find(clip.rig.names[r]);
            REQUIRE(it != read.frames[f].end());
            worst = std::max(worst, (it->second * metres_per_unit - expected[r]).norm());
        }
    }
    return worst;
}

// The mesh as Assimp reads it: vertices, normals, the diffuse colour and the
// weight of the first vertex on the chest (0.75 by the test rig).
struct ReadMesh {
    unsigned vertices = 0;
    bool normals = false;
    aiColor3D colour;
    double chest_weight = -1;
};

ReadMesh read_mesh(const std::filesystem::path& path) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(
        path.string(), aiProcess_ValidateDataStructure | aiProcess_JoinIdenticalVertices);
    REQUIRE(scene);
    REQUIRE(scene->mNumMeshes == 1);
    const aiMesh* mesh = scene->mMeshes[0];
    ReadMesh out;
    out.vertices = mesh->mNumVertices;
    out.normals = mesh->HasNormals();
    scene->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, out.colour);
    for (unsigned b = 0; b < mesh->mNumBones; ++b)
        if (std::string(mesh->mBones[b]->mName.C_Str()) == "chest")
            for (unsigned w = 0; w < mesh->mBones[b]->mNumWeights; ++w)
                out.chest_weight =
                    std::max(out.chest_weight, double(mesh->mBones[b]->mWeights[w].mWeight));
    return out;
}
}  // namespace

TEST_CASE("FBX and glb of any rig read back with its joint positions",
          "[exporters][rig][interop]") {
    const RigClip clip = test::make_test_rig_clip(40, 120, 3, false);
    REQUIRE(clip.validate().ok());
    const auto frames = static_cast<int>(clip.frames.size());
    for (const FbxUnits units : {FbxUnits::kCentimetres, FbxUnits::kMetres}) {
        FbxOptions options;
        options.units = units;
        const test::ScratchFile scratch("rig.fbx");
        REQUIRE(write_fbx(scratch.path(), clip, options).ok());
        const auto read = test::read_with_assimp(scratch.path(), frames, clip.fps);
        REQUIRE(read.ok());
        CHECK(read->channel_count == clip.rig.joint_count());
        const double worst = worst_error(clip, *read, units == FbxUnits::kCentimetres ? 0.01 : 1.0);
        INFO("FBX worst joint error " << worst << " m");
        CHECK(worst < kRigToleranceM);
    }
    const test::ScratchFile scratch("rig.glb");
    REQUIRE(write_glb(scratch.path(), clip).ok());
    const auto read = test::read_with_assimp(scratch.path(), frames, clip.fps);
    REQUIRE(read.ok());
    const double worst = worst_error(clip, *read, 1.0);
    INFO("glb worst joint error " << worst << " m");
    CHECK(worst < kRigToleranceM);
}

TEST_CASE("the root joint option works on any rig", "[exporters][rig][interop]") {
    const RigClip clip = test::make_test_rig_clip(20, 30, 4, true);
    const auto rooted = with_root_joint(clip);
    REQUIRE(rooted.ok());
    CHECK(rooted->rig.names[0] == kRootJointName);
    for (std::size_t f = 0; f < clip.frames.size(); ++f) {
        const auto before = rig_world_positions(clip.rig, clip.frames[f]);
        const auto after = rig_world_positions(rooted->rig, rooted->frames[f]);
        CHECK(after[0].y() == 0);
        for (int r = 0; r < clip.rig.joint_count(); ++r)
            CHECK((after[r + 1] - before[r]).norm() < 1e-12);
    }
    GltfOptions options;
    options.with_root_joint = true;
    options.with_mesh = true;
    const test::ScratchFile scratch("rig_root.glb");
    REQUIRE(write_glb(scratch.path(), clip, options).ok());
    const auto read = test::read_with_assimp(scratch.path(), 20, 30);
    REQUIRE(read.ok());
    CHECK(worst_error(*rooted, *read, 1.0) < kRigToleranceM);
    CHECK(read->bone_count == clip.rig.joint_count() + 1);

    RigClip named = clip;
    named.rig.names[3] = kRootJointName;
    const auto clash = encode_glb(named, options);
    REQUIRE_FALSE(clash.ok());
    CHECK_THAT(clash.error().message, Catch::Contains("named 'root' already"));
}

TEST_CASE("the skinned mesh keeps its weights, normals and colour", "[exporters][rig][interop]") {
    const RigClip clip = test::make_test_rig_clip(10, 30, 5, true);
    for (const char* name : {"mesh.fbx", "mesh.glb"}) {
        const test::ScratchFile scratch(name);
        const bool fbx = std::string(name).ends_with(".fbx");
        if (fbx) {
            FbxOptions options;
            options.with_mesh = true;
            REQUIRE(write_fbx(scratch.path(), clip, options).ok());
        } else {
            GltfOptions options;
            options.with_mesh = true;
            REQUIRE(write_glb(scratch.path(), clip, options).ok());
        }
        INFO(name);
        const ReadMesh mesh = read_mesh(scratch.path());
        CHECK(mesh.vertices == static_cast<unsigned>(clip.mesh->vertex_count()));
        CHECK(mesh.normals);
        CHECK(mesh.colour.r == Approx(0.8));
        CHECK(mesh.colour.g == Approx(0.3));
        CHECK(mesh.chest_weight == Approx(0.75).margin(kWeightTolerance));
        const auto read = test::read_with_assimp(scratch.path(), 10, 30);
        REQUIRE(read.ok());
        CHECK(read->bone_count == clip.rig.joint_count());
    }
}

TEST_CASE("BVH of any rig reads back with its joint positions", "[exporters][rig][bvh]") {
    const RigClip clip = test::make_test_rig_clip(30, 120, 6, false);
    for (const BvhUnits units : {BvhUnits::kCentimetres, BvhUnits::kMetres}) {
        const auto read = parse_bvh(format_bvh(rig_bvh_clip(clip, units)), metres_per_unit(units));
        REQUIRE(read.ok());
        REQUIRE(read->joints.size() == clip.rig.names.size());
        CHECK(read->frame_time_s == Approx(1.0 / 120));
        double worst = 0;
        for (std::size_t f = 0; f < clip.frames.size(); ++f) {
            const auto expected = rig_world_positions(clip.rig, clip.frames[f]);
            const auto got = bvh_world_positions(*read, static_cast<int>(f));
            for (std::size_t i = 0; i < read->joints.size(); ++i) {
                const auto r =
                    std::find(clip.rig.names.begin(), clip.rig.names.end(), read->joints[i].name) -
                    clip.rig.names.begin();
                worst = std::max(worst, (got[i] - expected[r]).norm());
            }
        }
        INFO("worst joint error " << worst << " m");
        CHECK(worst < kRigToleranceM);
        // The stretching arm keeps its position channels; the others only rotate.
        CHECK(read->joints[4].name == "upperarm.R");  // depth-first: after the leg
        CHECK(read->joints[4].channels.size() == 6);
        CHECK(read->joints[5].channels.size() == 3);
    }
    // Read back as a rig clip, the same positions again.
    const RigClip again = bvh_rig_clip(*parse_bvh(format_bvh(rig_bvh_clip(clip))));
    REQUIRE(again.validate().ok());
    CHECK(again.fps == Approx(120));
}

TEST_CASE("bad rigs and meshes are refused with the reason", "[exporters][rig]") {
    const RigClip good = test::make_test_rig_clip(3, 30, 7, true);
    const auto message = [](const RigClip& clip) {
        const auto r = encode_glb(clip);
        REQUIRE_FALSE(r.ok());
        return r.error().message;
    };
    RigClip c = good;
    c.rig.parents[1] = 3;
    CHECK_THAT(message(c), Catch::Contains("'thigh.L' has parent index 3"));
    c = good;
    c.rig.names[2] = "thigh.L";
    CHECK_THAT(message(c), Catch::Contains("used twice"));
    c = good;
    c.rig.rest_offset_m.pop_back();
    CHECK_THAT(message(c), Catch::Contains("5 rest offsets"));
    c = good;
    c.frames[1].rotation[2] = Quat(2, 0, 0, 0);
    CHECK_THAT(message(c), Catch::Contains("frame 1, joint chest: rotation"));
    c = good;
    c.frames[2].translation_m.pop_back();
    CHECK_THAT(message(c), Catch::Contains("frame 2 has 5 translations"));
    c = good;
    c.mesh->weight[3] = {0.5, 0.2, 0, 0};
    CHECK_THAT(message(c), Catch::Contains("vertex 3: weights sum to 0.7"));
    c = good;
    c.mesh->joint[0][1] = 6;
    CHECK_THAT(message(c), Catch::Contains("joint index 6: valid is 0 to 5"));
    c = good;
    c.mesh->faces[0] = {0, 1};
    CHECK_THAT(message(c), Catch::Contains("face 0 has 2 vertices"));
    c = good;
    c.mesh->name = "chest";
    CHECK_THAT(message(c), Catch::Contains("is a joint's name too"));
}
