// Assimp reads a clip reachdb wrote on a user's character (BVH, FBX or glb)
// and checks, on the animation it plays (each node's keys at every frame),
// that at the last frame the hand bone's end (the mean of its child bones'
// heads, --reach-point hand-end) is within 1 mm of the goal and the feet
// stay within 1 mm of where they start.
//   assimp_check_retarget <clip> <hand bone> <goal x,y,z in m> <foot>,<foot>
#include <assimp/config.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {
constexpr double kToleranceM = 1e-3;  // the 1 mm

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, ',');) out.push_back(item);
    return out;
}

template <typename Key>
const Key& key_at(const Key* keys, unsigned count, unsigned frame) {
    return keys[std::min(frame, count - 1)];
}

struct Evaluator {
    const aiScene* scene;
    std::map<std::string, const aiNodeAnim*> channels;
    std::map<std::string, aiVector3D> world;  // node heads, file units
    std::map<std::string, std::string> parent;

    void walk(const aiNode* n, const aiMatrix4x4& up, unsigned frame) {
        aiMatrix4x4 local = n->mTransformation;
        if (auto c = channels.find(n->mName.C_Str()); c != channels.end()) {
            const aiNodeAnim* a = c->second;
            const aiVector3D t = key_at(a->mPositionKeys, a->mNumPositionKeys, frame).mValue;
            const aiQuaternion q = key_at(a->mRotationKeys, a->mNumRotationKeys, frame).mValue;
            const aiVector3D s = key_at(a->mScalingKeys, a->mNumScalingKeys, frame).mValue;
            local = aiMatrix4x4(s, q, t);
        }
        const aiMatrix4x4 ws = up * local;
        world[n->mName.C_Str()] = aiVector3D(ws.a4, ws.b4, ws.c4);
        for (unsigned i = 0; i < n->mNumChildren; ++i) {
            parent[n->mChildren[i]->mName.C_Str()] = n->mName.C_Str();
            walk(n->mChildren[i], ws, frame);
        }
    }
};
}  // namespace

int main(int argc, char** argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: %s <clip> <hand bone> <goal x,y,z> <foot>,<foot>\n", argv[0]);
        return 2;
    }
    const std::string path = argv[1], hand = argv[2];
    const std::vector<std::string> g = split(argv[3]), feet = split(argv[4]);
    const aiVector3D goal(std::stof(g[0]), std::stof(g[1]), std::stof(g[2]));
    Assimp::Importer importer;
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
    const aiScene* scene = importer.ReadFile(path, 0);
    if (!scene || scene->mNumAnimations == 0) {
        std::printf("FAIL: %s: %s\n", path.c_str(),
                    scene ? "no animation" : importer.GetErrorString());
        return 1;
    }
    // Units: reachdb's BVH is in centimetres, FBX says so in UnitScaleFactor, glTF is metres.
    double m_per_unit = 1;
    if (path.ends_with(".bvh")) m_per_unit = 0.01;
    if (path.ends_with(".fbx")) {
        double cm = 1;
        float cm_f = 1;
        if (scene->mMetaData && !scene->mMetaData->Get("UnitScaleFactor", cm) &&
            scene->mMetaData->Get("UnitScaleFactor", cm_f))
            cm = cm_f;
        m_per_unit = 0.01 * cm;
    }
    Evaluator e{scene, {}, {}, {}};
    const aiAnimation* anim = scene->mAnimations[0];
    unsigned frames = 0;
    for (unsigned i = 0; i < anim->mNumChannels; ++i) {
        const aiNodeAnim* a = anim->mChannels[i];
        e.channels[a->mNodeName.C_Str()] = a;
        frames = std::max({frames, a->mNumPositionKeys, a->mNumRotationKeys});
    }
    std::map<std::string, aiVector3D> first;
    double slide_m = 0;
    for (unsigned f = 0; f < frames; ++f) {
        e.walk(scene->mRootNode, aiMatrix4x4(), f);
        for (const std::string& foot : feet) {
            if (!e.world.count(foot)) {
                std::printf("FAIL: no node %s\n", foot.c_str());
                return 1;
            }
            if (f == 0) first[foot] = e.world[foot];
            slide_m =
                std::max(slide_m, double((e.world[foot] - first[foot]).Length()) * m_per_unit);
        }
    }
    aiVector3D sum(0, 0, 0);
    int children = 0;
    for (const auto& [name, up] : e.parent)
        if (up == hand) sum += e.world[name], ++children;
    if (children == 0) {
        std::printf("FAIL: hand %s has no children\n", hand.c_str());
        return 1;
    }
    const aiVector3D end = sum / float(children) * float(m_per_unit);
    const double error_m = (end - goal).Length();
    std::printf(
        "assimp_check_retarget: %s: %u frames, hand end %.3f mm from the goal, feet "
        "moved %.3f mm\n",
        path.c_str(), frames, error_m * 1e3, slide_m * 1e3);
    if (error_m > kToleranceM || slide_m > kToleranceM) {
        std::printf("FAIL\n");
        return 1;
    }
    std::printf("OK\n");
    return 0;
}
