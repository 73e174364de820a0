// Assimp (the C++ library, as a game engine's importer uses it) against a
// reference.json of joint world positions (tests/mocap_cli/mocap_setup.py,
// tests/exporters_fbx/interop_clip_tool): every joint at every reference
// frame, by time, within the tolerance.
//   assimp_clip_check TOLERANCE_M REFERENCE.json FILE...
// Prints "OK: ..." when every file passes, "FAILED ..." lines otherwise.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/exporters_fbx/assimp_sampling.hpp"

using namespace reachdb;

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: assimp_clip_check TOLERANCE_M REFERENCE.json FILE...\n");
        return 2;
    }
    const double tolerance_m = std::atof(argv[1]);
    const nlohmann::json reference = nlohmann::json::parse(std::ifstream(argv[2]));
    bool failed = false;
    for (int a = 3; a < argc; ++a) {
        const std::filesystem::path path = argv[a];
        const nlohmann::json& entry = reference.at(path.filename().string());
        const double fps = entry["fps"].get<double>();
        const int frame_count = entry["frame_count"].get<int>();
        const auto clip = test::read_with_assimp(path, frame_count, fps);
        if (!clip) {
            std::printf("FAILED %s\n", clip.error().message.c_str());
            failed = true;
            continue;
        }
        // FBX positions are in file units (UnitScaleFactor: centimetres per unit); glTF's metres.
        const double metres_per_unit =
            path.extension() == ".fbx" ? clip->unit_scale_factor / 100 : 1.0;
        double worst = 0;
        std::string worst_at;
        int compared = 0;
        for (const auto& [frame_text, joints] : entry["frames"].items()) {
            const int f = std::stoi(frame_text);
            for (const auto& [name, xyz] : joints.items()) {
                const auto it = clip->frames[f].find(name);
                if (it == clip->frames[f].end()) {
                    std::printf("FAILED %s: no joint %s\n", path.filename().c_str(), name.c_str());
                    return 1;
                }
                const Vec3 want(xyz[0].get<double>(), xyz[1].get<double>(), xyz[2].get<double>());
                const double d = (it->second * metres_per_unit - want).norm();
                if (d > worst) {
                    worst = d;
                    worst_at = name + " at frame " + frame_text;
                }
            }
            ++compared;
        }
        const bool ok = worst <= tolerance_m && compared == frame_count &&
                        std::abs(clip->duration_s - (frame_count - 1) / fps) < 1e-6;
        std::printf("%sassimp %s: worst joint error %.2e m (%s) over %d frames, %g s\n",
                    ok ? "" : "FAILED ", path.filename().c_str(), worst, worst_at.c_str(), compared,
                    clip->duration_s);
        failed = failed || !ok;
    }
    if (!failed) std::printf("OK: Assimp agrees with the reference on %d files\n", argc - 3);
    return failed ? 1 : 0;
}
