#include "exporters/character_reader.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <fstream>
#include <functional>
#include <set>
#include <string>

#include "core/text.hpp"

namespace reachdb {

namespace {
std::string extension_of(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// Assimp's FBX importer names the helper nodes of a pivot chain
// "<bone>_$AssimpFbx$_<part>"; AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS off folds
// them, and any left are folded here.
// The scene root Assimp makes to hold a file's top nodes (FBX "RootNode",
// glTF "ROOT", Collada "Scene"); a BVH's or a one-rooted glTF's root node is
// the file's own top joint.
bool is_assimp_root(const aiNode& node) {
    const std::string_view name = node.mName.C_Str();
    return name.empty() || name == "RootNode" || name == "ROOT" || name == "Scene";
}

bool is_pivot_helper(const aiNode& node) {
    return std::string_view(node.mName.C_Str()).find("_$AssimpFbx$_") != std::string_view::npos;
}

// A node that carries meshes: its world transform (file units, with scale)
// and the bone it hangs below (-1: none).
struct MeshNode {
    const aiNode* node;
    aiMatrix4x4 world;
    int bone;
};

struct Walker {
    std::set<std::string> not_bones;  // cameras and lights
    std::vector<MeshNode> mesh_nodes;
    double metres_per_unit = 1;
    CharacterRig rig;
    std::vector<RigTransform> world;  // per bone, metres, no scale

    void walk(const aiNode& node, const aiMatrix4x4& parent_ws, int parent_bone, bool is_root) {
        const aiMatrix4x4 ws = parent_ws * node.mTransformation;
        int bone = parent_bone;
        const bool mesh_leaf = node.mNumMeshes > 0 && node.mNumChildren == 0;
        if (node.mNumMeshes > 0) mesh_nodes.push_back({&node, ws, parent_bone});
        if (!(is_root && is_assimp_root(node)) && !mesh_leaf && !is_pivot_helper(node) &&
            !not_bones.count(node.mName.C_Str())) {
            aiVector3D scale, position;
            aiQuaternion rotation;
            ws.Decompose(scale, rotation, position);
            const RigTransform here{
                Vec3(position.x, position.y, position.z) * metres_per_unit,
                Quat(rotation.w, rotation.x, rotation.y, rotation.z).normalized()};
            const RigTransform up =
                parent_bone < 0 ? RigTransform{} : world[std::size_t(parent_bone)];
            const Quat inv = up.rotation.conjugate();
            bone = rig.bone_count();
            rig.names.emplace_back(node.mName.C_Str());
            rig.parents.push_back(parent_bone);
            rig.rest_translation_m.push_back(inv * (here.translation_m - up.translation_m));
            rig.rest_rotation.push_back((inv * here.rotation).normalized());
            world.push_back(here);
        }
        for (unsigned c = 0; c < node.mNumChildren; ++c) walk(*node.mChildren[c], ws, bone, false);
    }
};

// The skinned meshes of the scene as one SkinnedMesh on the rig: vertices
// in the bind pose (the mesh node's world transform, metres), up to 4 bone
// weights each (the largest, renormalised), the bind pose of each bone from
// its inverse bind matrix (the rest pose for bones no mesh binds).
std::optional<SkinnedMesh> skinned_mesh(const aiScene& scene, const Walker& w,
                                        const CharacterRig& rig) {
    SkinnedMesh out;
    out.bind_ws.resize(w.world.size());
    for (std::size_t b = 0; b < w.world.size(); ++b) {
        out.bind_ws[b].setIdentity();
        out.bind_ws[b].linear() = w.world[b].rotation.toRotationMatrix();
        out.bind_ws[b].translation() = w.world[b].translation_m;
    }
    for (const MeshNode& node : w.mesh_nodes) {
        for (unsigned k = 0; k < node.node->mNumMeshes; ++k) {
            const aiMesh& mesh = *scene.mMeshes[node.node->mMeshes[k]];
            const int base = out.vertex_count();
            std::vector<std::vector<std::pair<double, int>>> influences(mesh.mNumVertices);
            for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
                const aiVector3D p = node.world * mesh.mVertices[v];
                out.position_m.push_back(Vec3(p.x, p.y, p.z) * w.metres_per_unit);
            }
            for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
                const aiFace& face = mesh.mFaces[f];
                if (face.mNumIndices < 3) continue;  // points and lines are no surface
                std::vector<int> indices;
                for (unsigned i = 0; i < face.mNumIndices; ++i)
                    indices.push_back(base + int(face.mIndices[i]));
                out.faces.push_back(std::move(indices));
            }
            for (unsigned i = 0; i < mesh.mNumBones; ++i) {
                const aiBone& bone = *mesh.mBones[i];
                const int b = rig.find(bone.mName.C_Str());
                if (b < 0) continue;
                // Bind pose: the mesh node's world times the inverse of the offset matrix.
                aiMatrix4x4 bind = node.world * aiMatrix4x4(bone.mOffsetMatrix).Inverse();
                aiVector3D scale, position;
                aiQuaternion rotation;
                bind.Decompose(scale, rotation, position);
                out.bind_ws[std::size_t(b)].linear() =
                    Quat(rotation.w, rotation.x, rotation.y, rotation.z)
                        .normalized()
                        .toRotationMatrix();
                out.bind_ws[std::size_t(b)].translation() =
                    Vec3(position.x, position.y, position.z) * w.metres_per_unit;
                for (unsigned k2 = 0; k2 < bone.mNumWeights; ++k2) {
                    const aiVertexWeight& vw = bone.mWeights[k2];
                    if (vw.mVertexId < mesh.mNumVertices && vw.mWeight > 0)
                        influences[vw.mVertexId].push_back({vw.mWeight, b});
                }
            }
            for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
                auto& in = influences[v];
                if (in.empty())
                    in.push_back({1.0, std::max(node.bone, 0)});  // rides its node's bone
                std::sort(in.begin(), in.end(), std::greater<>());
                in.resize(std::min<std::size_t>(in.size(), 4));
                double sum = 0;
                for (const auto& [weight, bone] : in) sum += weight;
                std::array<int, 4> joints{0, 0, 0, 0};
                std::array<double, 4> weights{0, 0, 0, 0};
                for (std::size_t i = 0; i < in.size(); ++i)
                    joints[i] = in[i].second, weights[i] = in[i].first / sum;
                out.joint.push_back(joints);
                out.weight.push_back(weights);
            }
        }
    }
    if (out.vertex_count() == 0) return std::nullopt;
    return out;
}

// Mesh nodes that are not below the skeleton's top, with their world transforms.
void collect_mesh_nodes(const aiNode& n, const aiMatrix4x4& parent_ws, Walker& w,
                        const aiNode& skeleton) {
    if (&n == &skeleton) return;
    const aiMatrix4x4 ws = parent_ws * n.mTransformation;
    if (n.mNumMeshes > 0) w.mesh_nodes.push_back({&n, ws, -1});
    for (unsigned c = 0; c < n.mNumChildren; ++c)
        collect_mesh_nodes(*n.mChildren[c], ws, w, skeleton);
}

// How many of the skin's bones a node's subtree holds.
int skin_bones_below(const aiNode& n, const std::set<std::string>& skin) {
    int count = skin.count(n.mName.C_Str()) ? 1 : 0;
    for (unsigned c = 0; c < n.mNumChildren; ++c) count += skin_bones_below(*n.mChildren[c], skin);
    return count;
}

// With a skin, the skeleton is the subtree of the lowest node that holds
// every skinned bone (an exporter's armature object above it, Blender's
// "Armature", is no bone); without one, the whole scene. The node's
// ancestors' transform goes in `above`.
const aiNode& skeleton_top(const aiScene& scene, aiMatrix4x4& above) {
    std::set<std::string> skin;
    for (unsigned m = 0; m < scene.mNumMeshes; ++m)
        for (unsigned b = 0; b < scene.mMeshes[m]->mNumBones; ++b)
            skin.insert(scene.mMeshes[m]->mBones[b]->mName.C_Str());
    const aiNode* n = scene.mRootNode;
    if (skin.empty()) return *n;
    const int all = skin_bones_below(*n, skin);
    for (bool deeper = true; deeper && !skin.count(n->mName.C_Str());) {
        deeper = false;
        for (unsigned c = 0; c < n->mNumChildren; ++c)
            if (skin_bones_below(*n->mChildren[c], skin) == all) {
                above = above * n->mTransformation;
                n = n->mChildren[c];
                deeper = true;
                break;
            }
    }
    return *n;
}

// BVH carries no unit: the one that makes the figure's extent a standing
// human's (1 to 2.3 m for the joints, which stop below the head's top).
double bvh_metres_per_unit(const aiScene& scene) {
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    struct Visit {
        static void run(const aiNode& n, const aiMatrix4x4& parent, Vec3& lo, Vec3& hi) {
            const aiMatrix4x4 ws = parent * n.mTransformation;
            const Vec3 p(ws.a4, ws.b4, ws.c4);
            lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
            for (unsigned c = 0; c < n.mNumChildren; ++c) run(*n.mChildren[c], ws, lo, hi);
        }
    };
    Visit::run(*scene.mRootNode, aiMatrix4x4(), lo, hi);
    const double extent = (hi - lo).maxCoeff();
    for (double unit : {1.0, 0.01, 0.0254, 0.001})
        if (extent * unit >= 1.0 && extent * unit <= 2.3) return unit;
    return 0.01;
}
}  // namespace

bool has_character_extension(const std::filesystem::path& path) {
    const std::string ext = extension_of(path);
    return ext == ".fbx" || ext == ".glb" || ext == ".gltf" || ext == ".bvh" || ext == ".dae";
}

Result<Character> read_character(const std::filesystem::path& path) {
    const std::string shown = printable(path.string());
    if (!has_character_extension(path))
        return unsupported_error(cat(shown, ": is not a character file reachdb reads: valid are ",
                                     ".fbx, .glb, .gltf, .bvh, .dae"));
    if (!std::ifstream(path, std::ios::binary)) return io_error(cat(shown, ": cannot be opened"));
    Assimp::Importer importer;
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
    // Assimp makes a mesh of bone shapes for a skeleton without one (BVH): no skin of the user's.
    importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
    // Collada nodes by their name attribute (the bone names), not their ids.
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_USE_COLLADA_NAMES, true);
    const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate);
    if (!scene || !scene->mRootNode)
        return corrupt_error(cat(shown, ": Assimp cannot read it: ", importer.GetErrorString()));
    Walker w;
    for (unsigned i = 0; i < scene->mNumCameras; ++i)
        w.not_bones.insert(scene->mCameras[i]->mName.C_Str());
    for (unsigned i = 0; i < scene->mNumLights; ++i)
        w.not_bones.insert(scene->mLights[i]->mName.C_Str());
    const std::string ext = extension_of(path);
    if (ext == ".fbx") {
        // FBX's default unit is the centimetre; Assimp keeps the factor as a
        // float or a double depending on the file's property type.
        double cm_per_unit = 1;
        float cm_per_unit_f = 1;
        if (scene->mMetaData && !scene->mMetaData->Get("UnitScaleFactor", cm_per_unit) &&
            scene->mMetaData->Get("UnitScaleFactor", cm_per_unit_f))
            cm_per_unit = cm_per_unit_f;
        w.metres_per_unit = 0.01 * cm_per_unit;
    } else if (ext == ".bvh") {
        w.metres_per_unit = bvh_metres_per_unit(*scene);
    }
    aiMatrix4x4 above;
    const aiNode& top = skeleton_top(*scene, above);
    w.walk(top, above, -1, &top == scene->mRootNode);
    // Meshes outside the skeleton's subtree (beside the armature) still skin it.
    if (&top != scene->mRootNode) collect_mesh_nodes(*scene->mRootNode, aiMatrix4x4(), w, top);
    if (w.rig.bone_count() == 0) return corrupt_error(cat(shown, ": holds no bones"));
    if (Status s = w.rig.validate(); !s.ok())
        return corrupt_error(cat(shown, ": ", s.error().message));
    Character c{std::move(w.rig), std::nullopt};
    c.mesh = skinned_mesh(*scene, w, c.rig);
    if (c.mesh)
        if (Status s = c.mesh->validate(c.rig.bone_count()); !s.ok())
            return corrupt_error(cat(shown, ": ", s.error().message));
    return c;
}

}  // namespace reachdb
