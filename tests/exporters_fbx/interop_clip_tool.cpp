// Writes the interop fixtures that tests/interop_fbx/*.py read back in real
// clients (Blender, Assimp): FBX and glTF files of one seeded clip in several
// variants, and reference.json with reachdb's forward-kinematics world
// positions (metres, Y up) of every joint at sample frames.
//   interop_clip_tool <output folder>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/forward_kinematics.hpp"
#include "exporters/fbx_writer.hpp"
#include "exporters/gltf_writer.hpp"
#include "tests/exporters_fbx/test_clip.hpp"

using namespace reachdb;

namespace {

struct Variant {
    const char* file;
    double fps;
    int frames;
    bool mesh, root_joint;
    FbxUnits units;
};

// Every variant differs in something an importer must honour.
constexpr Variant kVariants[] = {
    {"clip_cm_30.fbx", 30, 46, false, false, FbxUnits::kCentimetres},
    {"clip_m_24.fbx", 24, 37, false, false, FbxUnits::kMetres},
    {"clip_mesh_60.fbx", 60, 61, true, false, FbxUnits::kCentimetres},
    {"clip_root_25.fbx", 25, 40, false, true, FbxUnits::kCentimetres},
    {"clip_custom_45.fbx", 45, 50, false, false, FbxUnits::kCentimetres},
    {"clip_30.glb", 30, 46, false, false, FbxUnits::kMetres},
    {"clip_root_24.glb", 24, 30, false, true, FbxUnits::kMetres},
    {"clip_mesh_root_30.glb", 30, 31, true, true, FbxUnits::kMetres},  // the unreal preset's glb
};

nlohmann::json positions(const Skeleton& skeleton, const Pose& pose, bool root_joint) {
    const WorldPose world = forward_kinematics(skeleton, pose);
    nlohmann::json out = nlohmann::json::object();
    for (int j = 0; j < kJointCount; ++j) {
        const Vec3& p = world.position_ws[j];
        out[std::string(kJointNames[j])] = {p.x(), p.y(), p.z()};
    }
    if (root_joint) out["root"] = {pose.root_ws.x(), 0.0, pose.root_ws.z()};
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: interop_clip_tool <output folder>\n");
        return 2;
    }
    const std::filesystem::path folder = argv[1];
    std::filesystem::create_directories(folder);
    const Skeleton skeleton = *make_skeleton(1.78);
    nlohmann::json reference = nlohmann::json::object();
    for (const Variant& v : kVariants) {
        const std::vector<Pose> frames = test::make_test_clip(skeleton, v.frames, 20261214);
        const std::filesystem::path path = folder / v.file;
        Status status;
        if (path.extension() == ".fbx") {
            FbxOptions options;
            options.units = v.units;
            options.with_mesh = v.mesh;
            options.with_root_joint = v.root_joint;
            options.clip_name = path.stem().string();
            status = write_fbx(path, skeleton, frames, v.fps, options);
        } else {
            GltfOptions options;
            options.with_root_joint = v.root_joint;
            options.with_mesh = v.mesh;
            options.clip_name = path.stem().string();
            status = write_glb(path, skeleton, frames, v.fps, options);
        }
        if (!status) {
            std::fprintf(stderr, "%s: %s\n", v.file, status.error().message.c_str());
            return 1;
        }
        nlohmann::json entry = {{"fps", v.fps},
                                {"frame_count", v.frames},
                                {"mesh", v.mesh},
                                {"root_joint", v.root_joint}};
        nlohmann::json samples = nlohmann::json::object();
        for (int f : {0, 1, v.frames / 3, v.frames / 2, v.frames - 1})
            samples[std::to_string(f)] = positions(skeleton, frames[f], v.root_joint);
        entry["frames"] = std::move(samples);
        reference[v.file] = std::move(entry);
    }
    std::ofstream(folder / "reference.json") << reference.dump(1) << "\n";
    return 0;
}
