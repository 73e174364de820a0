// interop_writer <folder>: writes each interop motion as <name>.bvh and, as
// <name>.json, our forward kinematics at its checked frames: the reference
// that blender_check.py compares Blender's import against.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/forward_kinematics.hpp"
#include "exporters/atomic_file.hpp"
#include "tests/interop/interop_motions.hpp"

using namespace reachdb;

namespace {
nlohmann::json xyz(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: interop_writer <folder>\n";
        return 2;
    }
    const std::filesystem::path folder = argv[1];
    std::filesystem::create_directories(folder);
    for (const interop::InteropMotion& m : interop::interop_motions()) {
        const BvhClip clip = humanoid_clip(m.skeleton, m.poses, m.fps, m.units);
        nlohmann::json ref;
        ref["name"] = m.name;
        ref["bvh"] = m.name + ".bvh";
        ref["metres_per_unit"] = clip.metres_per_unit;
        ref["frame_time_s"] = clip.frame_time_s;
        ref["frame_count"] = clip.frames.size();
        ref["tolerance_m"] = interop::kInteropToleranceM;
        for (int f : m.checked_frames) {
            const WorldPose w = forward_kinematics(m.skeleton, m.poses[f]);
            nlohmann::json joints;
            for (int j = 0; j < kJointCount; ++j)
                joints[std::string(kJointNames[j])] = xyz(w.position_ws[j]);
            ref["frames"].push_back(
                {{"frame", f}, {"joints", joints}, {"palm", xyz(palm_position_ws(m.skeleton, w))}});
        }
        for (const auto& [file, text] : {std::pair{folder / (m.name + ".bvh"), format_bvh(clip)},
                                         std::pair{folder / (m.name + ".json"), ref.dump(1)}}) {
            if (Status s = write_file_atomic(file, text); !s) {
                std::cerr << "interop_writer: " << s.error().message << "\n";
                return 2;
            }
        }
    }
    std::cout << "interop_writer: wrote " << interop::interop_motions().size() << " motions to "
              << folder << "\n";
    return 0;
}
