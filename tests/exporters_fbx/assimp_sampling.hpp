#pragma once
// Read a file back through Assimp (the real importer, not our writer's view
// of it) and sample every node's world position at each frame, so tests can
// compare against reachdb's forward kinematics.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "core/result.hpp"

namespace reachdb::test {

struct AssimpClip {
    int animation_count = 0;
    int channel_count = 0;
    double duration_s = 0;  // mDuration / mTicksPerSecond
    int mesh_count = 0;
    int bone_count = 0;  // bones over all meshes
    double unit_scale_factor =
        1;  // FBX UnitScaleFactor metadata (centimetres per file unit), 1 when absent
    // World positions per node name, in file units, at times frame / fps.
    std::vector<std::map<std::string, Vec3>> frames;
};

Result<AssimpClip> read_with_assimp(const std::filesystem::path& path, int frame_count, double fps);

}  // namespace reachdb::test
