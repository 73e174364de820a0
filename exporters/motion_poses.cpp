#include "exporters/motion_poses.hpp"

#include "core/forward_kinematics.hpp"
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

Result<std::vector<Vec3>> palm_path_ws(const Skeleton& skeleton, const Motion& motion) {
    const std::vector<PoseVector>& poses = motion.frames.empty() ? motion.keyframes : motion.frames;
    const int hand = motion.hand == Hand::kLeft ? kLeftHand : kRightHand;
    std::vector<Vec3> path;
    path.reserve(poses.size());
    for (const PoseVector& v : poses) {
        REACHDB_ASSIGN_OR_RETURN(const Pose pose, unpack_pose(v));
        path.push_back(
            to_world(forward_kinematics(skeleton, pose), hand, skeleton.end_site_ls[hand]));
    }
    return path;
}

}  // namespace reachdb
