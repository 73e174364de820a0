// blender_export_check <folder>: our reader on what Blender 3.4's BVH
// exporter wrote (blender_check.py): metres, Blender's Z-up axes, its channel
// layout (6 channels on bones that are not connected, "Frame Time" with 6
// decimals). Every joint and the palm must land within 1 mm of our forward
// kinematics in the reference JSON. Exits 1 on a mismatch, 2 on bad input.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "exporters/bvh.hpp"

using namespace reachdb;

namespace {
// Blender's axes (Z up, front -Y) back to ours (Y up, front +Z).
Vec3 to_reachdb_axes(const Vec3& v) { return Vec3(v.x(), v.z(), -v.y()); }

std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}
}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: blender_export_check <folder>\n";
        return 2;
    }
    int motions = 0, failures = 0;
    for (const auto& entry : std::filesystem::directory_iterator(argv[1])) {
        if (entry.path().extension() != ".json") continue;
        const nlohmann::json ref = nlohmann::json::parse(read_text(entry.path()));
        const std::string name = ref["name"];
        const std::filesystem::path bvh = entry.path().parent_path() / (name + ".blender.bvh");
        auto clip = parse_bvh(read_text(bvh), 1.0);
        if (!clip) {
            std::cerr << "blender_export_check: " << bvh << ": " << clip.error().message << "\n";
            return 1;
        }
        const double tolerance_m = ref["tolerance_m"];
        double worst = 0;
        for (const auto& frame : ref["frames"]) {
            const int f = frame["frame"];
            const std::vector<Vec3> p = bvh_world_positions(*clip, f);
            const std::vector<Quat> r = bvh_world_rotations(*clip, f);
            for (size_t j = 0; j < clip->joints.size(); ++j) {
                const BvhJoint& joint = clip->joints[j];
                std::vector<std::pair<std::string, Vec3>> points;
                if (frame["joints"].contains(joint.name)) points.emplace_back(joint.name, p[j]);
                if (joint.name == "RightHand" && joint.end_site)
                    points.emplace_back("palm",
                                        p[j] + r[j] * (*joint.end_site * clip->metres_per_unit));
                for (const auto& [point, got_blender] : points) {
                    const auto& e = point == "palm" ? frame["palm"] : frame["joints"][point];
                    const Vec3 expected(e[0].get<double>(), e[1].get<double>(), e[2].get<double>());
                    const double error = (to_reachdb_axes(got_blender) - expected).norm();
                    worst = std::max(worst, error);
                    if (error > tolerance_m) {
                        ++failures;
                        std::cout << "blender_export_check: " << name << " frame " << f << " "
                                  << point << ": " << error * 1000 << " mm\n";
                    }
                }
            }
        }
        std::cout << "blender_export_check: " << name << ": " << clip->joints.size() << " joints, "
                  << clip->frames.size() << " frames, worst error " << worst * 1000 << " mm\n";
        ++motions;
    }
    std::cout << "blender_export_check: " << motions << " motions, "
              << (failures || motions == 0 ? "FAILED" : "all within tolerance") << "\n";
    return failures || motions == 0 ? 1 : 0;
}
