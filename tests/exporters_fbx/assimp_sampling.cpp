#include "tests/exporters_fbx/assimp_sampling.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>

#include "core/text.hpp"

namespace reachdb::test {

namespace {

Vec3 to_vec(const aiVector3D& v) { return Vec3(v.x, v.y, v.z); }
Quat to_quat(const aiQuaternion& q) { return Quat(q.w, q.x, q.y, q.z); }

// Linear interpolation between the keys around t (keys sorted by time).
template <class Key, class Value, class Lerp>
Value sample(const Key* keys, unsigned count, double t, Lerp lerp) {
    if (t <= keys[0].mTime || count == 1) return lerp(keys[0].mValue, keys[0].mValue, 0.0);
    for (unsigned k = 1; k < count; ++k)
        if (t <= keys[k].mTime) {
            const double a = (t - keys[k - 1].mTime) / (keys[k].mTime - keys[k - 1].mTime);
            return lerp(keys[k - 1].mValue, keys[k].mValue, a);
        }
    return lerp(keys[count - 1].mValue, keys[count - 1].mValue, 0.0);
}

Eigen::Affine3d local_at(const aiNode* node, const aiNodeAnim* channel, double ticks) {
    if (!channel) {
        Eigen::Matrix4d m;
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) m(r, c) = node->mTransformation[r][c];
        return Eigen::Affine3d(m);
    }
    const Vec3 t =
        channel->mNumPositionKeys == 0
            ? Vec3::Zero()
            : sample<aiVectorKey, Vec3>(channel->mPositionKeys, channel->mNumPositionKeys, ticks,
                                        [](const aiVector3D& a, const aiVector3D& b, double s) {
                                            return Vec3(to_vec(a) * (1 - s) + to_vec(b) * s);
                                        });
    const Quat q =
        channel->mNumRotationKeys == 0
            ? Quat::Identity()
            : sample<aiQuatKey, Quat>(channel->mRotationKeys, channel->mNumRotationKeys, ticks,
                                      [](const aiQuaternion& a, const aiQuaternion& b, double s) {
                                          return to_quat(a).slerp(s, to_quat(b));
                                      });
    const Vec3 scale =
        channel->mNumScalingKeys == 0 ? Vec3::Ones() : to_vec(channel->mScalingKeys[0].mValue);
    Eigen::Affine3d local = Eigen::Affine3d::Identity();
    local.translate(t).rotate(q.normalized()).scale(scale);
    return local;
}

void walk(const aiNode* node, const Eigen::Affine3d& parent, const aiAnimation* anim, double ticks,
          std::map<std::string, Vec3>& out) {
    const aiNodeAnim* channel = nullptr;
    for (unsigned c = 0; anim && c < anim->mNumChannels; ++c)
        if (anim->mChannels[c]->mNodeName == node->mName) channel = anim->mChannels[c];
    const Eigen::Affine3d world = parent * local_at(node, channel, ticks);
    out[node->mName.C_Str()] = world.translation();
    for (unsigned i = 0; i < node->mNumChildren; ++i)
        walk(node->mChildren[i], world, anim, ticks, out);
}

}  // namespace

Result<AssimpClip> read_with_assimp(const std::filesystem::path& path, int frame_count,
                                    double fps) {
    Assimp::Importer importer;
    // Keep one node per FBX model: without pivots there is nothing to preserve.
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
    const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
    if (!scene) return Error{cat("Assimp cannot read ", path, ": ", importer.GetErrorString())};
    AssimpClip clip;
    clip.animation_count = static_cast<int>(scene->mNumAnimations);
    clip.mesh_count = static_cast<int>(scene->mNumMeshes);
    for (unsigned m = 0; m < scene->mNumMeshes; ++m)
        clip.bone_count += static_cast<int>(scene->mMeshes[m]->mNumBones);
    if (scene->mMetaData) {
        double factor = 0;
        float factor_f = 0;
        if (scene->mMetaData->Get("UnitScaleFactor", factor))
            clip.unit_scale_factor = factor;
        else if (scene->mMetaData->Get("UnitScaleFactor", factor_f))
            clip.unit_scale_factor = factor_f;
    }
    const aiAnimation* anim = scene->mNumAnimations > 0 ? scene->mAnimations[0] : nullptr;
    double ticks_per_second = 1;
    if (anim) {
        clip.channel_count = static_cast<int>(anim->mNumChannels);
        ticks_per_second = anim->mTicksPerSecond > 0 ? anim->mTicksPerSecond : 1;
        clip.duration_s = anim->mDuration / ticks_per_second;
    }
    for (int f = 0; f < frame_count; ++f) {
        std::map<std::string, Vec3> positions;
        walk(scene->mRootNode, Eigen::Affine3d::Identity(), anim, f / fps * ticks_per_second,
             positions);
        clip.frames.push_back(std::move(positions));
    }
    return clip;
}

}  // namespace reachdb::test
