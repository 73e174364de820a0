#include "exporters/clip_names.hpp"

#include <cctype>
#include <cstdio>
#include <filesystem>

namespace reachdb {

std::string reach_clip_stem(int64_t motion_id, double height_m, double velocity_mps,
                            const Vec3& goal_ws) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "reach_%06lld_h%.2f_v%.2f_g%+.2f%+.2f%+.2f",
                  static_cast<long long>(motion_id), height_m, velocity_mps, goal_ws.x(),
                  goal_ws.y(), goal_ws.z());
    return buf;
}

std::string imported_clip_stem(int64_t motion_id, const std::string& original_file_name) {
    std::string stem = std::filesystem::path(original_file_name).stem().string();
    for (char& c : stem)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
    char buf[32];
    std::snprintf(buf, sizeof buf, "imported_%06lld", static_cast<long long>(motion_id));
    std::string out = buf;
    if (!stem.empty()) out += "_" + stem.substr(0, 60);
    return out;
}

}  // namespace reachdb
