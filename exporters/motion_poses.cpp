#include "exporters/motion_poses.hpp"

#include "core/text.hpp"

namespace reachdb {

Result<std::vector<Pose>> motion_poses(const Motion& motion) {
    if (motion.frames.empty()) return Error{"motion has 0 frames: valid is at least 1"};
    std::vector<Pose> poses;
    poses.reserve(motion.frames.size());
    for (std::size_t f = 0; f < motion.frames.size(); ++f) {
        Result<Pose> pose = unpack_pose(motion.frames[f]);
        if (!pose)
            return Error{cat("motion frame ", f, ": ", pose.error().message), pose.error().kind};
        poses.push_back(std::move(*pose));
    }
    return poses;
}

}  // namespace reachdb
