#include "exporters/character_reader.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <fstream>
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
bool is_pivot_helper(const aiNode& node) {
    return std::string_view(node.mName.C_Str()).find("_$AssimpFbx$_") != std::string_view::npos;
}

struct Walker {
    std::set<std::string> not_bones;  // cameras and lights
    double metres_per_unit = 1;
    CharacterRig rig;
    std::vector<RigTransform> world;  // per bone, metres, no scale

    void walk(const aiNode& node, const aiMatrix4x4& parent_ws, int parent_bone, bool is_root) {
        const aiMatrix4x4 ws = parent_ws * node.mTransformation;
        int bone = parent_bone;
        const bool mesh_leaf = node.mNumMeshes > 0 && node.mNumChildren == 0;
        if (!is_root && !mesh_leaf && !is_pivot_helper(node) &&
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

Result<CharacterRig> read_character(const std::filesystem::path& path) {
    const std::string shown = printable(path.string());
    if (!has_character_extension(path))
        return unsupported_error(cat(shown, ": is not a character file reachdb reads: valid are ",
                                     ".fbx, .glb, .gltf, .bvh, .dae"));
    if (!std::ifstream(path, std::ios::binary)) return io_error(cat(shown, ": cannot be opened"));
    Assimp::Importer importer;
    importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
    const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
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
    w.walk(*scene->mRootNode, aiMatrix4x4(), -1, true);
    if (w.rig.bone_count() == 0) return corrupt_error(cat(shown, ": holds no bones"));
    if (Status s = w.rig.validate(); !s.ok())
        return corrupt_error(cat(shown, ": ", s.error().message));
    return std::move(w.rig);
}

}  // namespace reachdb
