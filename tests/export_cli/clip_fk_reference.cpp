// reachdb's forward kinematics of every frame of an export's clips, the
// reference the Godot and Blender checks compare with (tests/godot/godot_cases.py,
// tests/export_cli/export_cases.py):
// each clip's motion read from the library and resampled as `reachdb
// export` wrote it (to its rate, or stretched onto its frame count when the
// blend space is time-normalised).
//   clip_fk_reference LIBRARY MANIFEST OUT.json
// OUT.json: { "<file>": [ { "<joint>": [x, y, z] } per frame ] }, metres, Y up.
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/forward_kinematics.hpp"
#include "core/resample.hpp"
#include "db/library.hpp"
#include "db/motion_store.hpp"
#include "exporters/motion_poses.hpp"

using namespace reachdb;

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: clip_fk_reference LIBRARY MANIFEST OUT.json\n");
        return 2;
    }
    auto lib = db::Library::open(argv[1], {.access = db::Access::kReadOnly});
    if (!lib) {
        std::fprintf(stderr, "clip_fk_reference: %s\n", lib.error().message.c_str());
        return 2;
    }
    const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(argv[2]));
    const bool stretched =
        manifest.contains("blend_space") && manifest["blend_space"]["time_normalized"].get<bool>();
    nlohmann::json out = nlohmann::json::object();
    for (const auto& clip : manifest["clips"]) {
        auto stored = db::read_motion(*lib, clip["motion_id"].get<int64_t>());
        if (!stored) {
            std::fprintf(stderr, "clip_fk_reference: %s\n", stored.error().message.c_str());
            return 1;
        }
        const Motion& motion = stored->record.motion;
        const std::vector<Pose> poses = *motion_poses(motion);
        const Skeleton skeleton = *make_skeleton(motion.params.height_m);
        const auto frame_count = clip["frame_count"].get<size_t>();
        const std::vector<Pose> frames =
            stretched ? resample_to_count(poses, frame_count)
                      : resample_poses(poses, motion.fps, clip["fps"].get<double>());
        if (frames.size() != frame_count) {
            std::fprintf(stderr, "clip_fk_reference: %zu frames, the manifest says %zu\n",
                         frames.size(), frame_count);
            return 1;
        }
        nlohmann::json list = nlohmann::json::array();
        for (const Pose& pose : frames) {
            const WorldPose world = forward_kinematics(skeleton, pose);
            nlohmann::json joints = nlohmann::json::object();
            for (int j = 0; j < kJointCount; ++j) {
                const Vec3& p = world.position_ws[j];
                joints[std::string(kJointNames[j])] = {p.x(), p.y(), p.z()};
            }
            list.push_back(std::move(joints));
        }
        out[clip["file"].get<std::string>()] = std::move(list);
    }
    std::ofstream(argv[3]) << out.dump() << "\n";
    return 0;
}
