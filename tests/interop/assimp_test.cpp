// Assimp's BVH importer reads our files with the same joint world positions
// as our forward kinematics: the node hierarchy evaluated with the animation
// channels at each checked frame, as a client engine would.
#include <assimp/anim.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <catch2/catch.hpp>
#include <filesystem>
#include <map>

#include "core/forward_kinematics.hpp"
#include "exporters/atomic_file.hpp"
#include "tests/interop/interop_motions.hpp"

using namespace reachdb;

namespace {

aiVector3D interpolate(const aiVectorKey* keys, unsigned count, double t) {
    if (count == 1 || t <= keys[0].mTime) return keys[0].mValue;
    for (unsigned i = 1; i < count; ++i)
        if (t <= keys[i].mTime) {
            const double u = (t - keys[i - 1].mTime) / (keys[i].mTime - keys[i - 1].mTime);
            return keys[i - 1].mValue +
                   static_cast<float>(u) * (keys[i].mValue - keys[i - 1].mValue);
        }
    return keys[count - 1].mValue;
}

aiQuaternion interpolate(const aiQuatKey* keys, unsigned count, double t) {
    if (count == 1 || t <= keys[0].mTime) return keys[0].mValue;
    for (unsigned i = 1; i < count; ++i)
        if (t <= keys[i].mTime) {
            const double u = (t - keys[i - 1].mTime) / (keys[i].mTime - keys[i - 1].mTime);
            aiQuaternion q;
            aiQuaternion::Interpolate(q, keys[i - 1].mValue, keys[i].mValue, static_cast<float>(u));
            return q.Normalize();
        }
    return keys[count - 1].mValue;
}

// World transforms of every node at animation time t (ticks).
void evaluate(const aiNode* node, const aiMatrix4x4& parent,
              const std::map<std::string, const aiNodeAnim*>& channels, double t,
              std::map<std::string, aiMatrix4x4>& world) {
    aiMatrix4x4 local = node->mTransformation;
    if (auto it = channels.find(node->mName.C_Str()); it != channels.end()) {
        const aiNodeAnim* c = it->second;
        const aiVector3D p = interpolate(c->mPositionKeys, c->mNumPositionKeys, t);
        const aiQuaternion q = interpolate(c->mRotationKeys, c->mNumRotationKeys, t);
        aiMatrix4x4 translation;
        aiMatrix4x4::Translation(p, translation);
        local = translation * aiMatrix4x4(q.GetMatrix());
    }
    world[node->mName.C_Str()] = parent * local;
    for (unsigned i = 0; i < node->mNumChildren; ++i)
        evaluate(node->mChildren[i], world[node->mName.C_Str()], channels, t, world);
}

Vec3 translation_m(const aiMatrix4x4& m, double metres_per_unit) {
    return Vec3(m.a4, m.b4, m.c4) * metres_per_unit;
}

}  // namespace

TEST_CASE("assimp reads our BVH with our joint world positions", "[interop][assimp]") {
    const std::filesystem::path folder =
        std::filesystem::temp_directory_path() / "reachdb-assimp-interop";
    std::filesystem::create_directories(folder);
    for (const interop::InteropMotion& m : interop::interop_motions()) {
        INFO(m.name);
        const BvhClip clip = humanoid_clip(m.skeleton, m.poses, m.fps, m.units);
        const std::filesystem::path file = folder / (m.name + ".bvh");
        REQUIRE(write_file_atomic(file, format_bvh(clip)).ok());

        Assimp::Importer importer;
        const aiScene* scene = importer.ReadFile(file.string(), 0);
        INFO(importer.GetErrorString());
        REQUIRE(scene != nullptr);
        REQUIRE(scene->mNumAnimations == 1);
        const aiAnimation* anim = scene->mAnimations[0];
        // One tick per BVH frame.
        CHECK(anim->mTicksPerSecond * clip.frame_time_s == Approx(1.0).epsilon(1e-6));
        CHECK(anim->mDuration == Approx(double(m.poses.size() - 1)));
        std::map<std::string, const aiNodeAnim*> channels;
        for (unsigned i = 0; i < anim->mNumChannels; ++i)
            channels[anim->mChannels[i]->mNodeName.C_Str()] = anim->mChannels[i];
        CHECK(channels.size() == static_cast<size_t>(kJointCount));

        double worst = 0;
        for (int f : m.checked_frames) {
            std::map<std::string, aiMatrix4x4> world;
            evaluate(scene->mRootNode, aiMatrix4x4(), channels, double(f), world);
            const WorldPose w = forward_kinematics(m.skeleton, m.poses[f]);
            for (int j = 0; j < kJointCount; ++j) {
                const std::string name(kJointNames[j]);
                REQUIRE(world.count(name) == 1);
                const double e =
                    (translation_m(world[name], clip.metres_per_unit) - w.position_ws[j]).norm();
                INFO("frame " << f << " joint " << name);
                CHECK(e < interop::kInteropToleranceM);
                worst = std::max(worst, e);
            }
            // Assimp names the End Site nodes after their joint.
            REQUIRE(world.count("EndSite_RightHand") == 1);
            const double e = (translation_m(world["EndSite_RightHand"], clip.metres_per_unit) -
                              palm_position_ws(m.skeleton, w))
                                 .norm();
            CHECK(e < interop::kInteropToleranceM);
            worst = std::max(worst, e);
        }
        WARN("assimp " << m.name << ": worst error " << worst * 1000 << " mm");
    }
    std::filesystem::remove_all(folder);
}
