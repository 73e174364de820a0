#include "core/limit_projection.hpp"

#include "core/joint_limits.hpp"

namespace reachdb {

namespace {
// Fast path: the principal decomposition inside the box is inside the range.
// Joints with a zero-width angle (clavicle, forearm and wrist twist, knee and
// toe) almost never pass it and are clamped, which leaves them on the range.
bool inside(int joint, const Quat& q) {
    const JointLimits& l = joint_limits(joint);
    const EulerAngles a = euler_from_quat(q, l.order);
    return (a.array() >= l.min_rad.array()).all() && (a.array() <= l.max_rad.array()).all();
}
}  // namespace

bool project_to_limits(Pose& pose) {
    bool changed = false;
    for (int j = 0; j < kJointCount; ++j) {
        if (inside(j, pose.local[j])) continue;
        pose.local[j] = canonical(clamp_to_limits(j, pose.local[j]));
        changed = true;
    }
    return changed;
}

Status project_frames_to_limits(std::vector<PoseVector>& frames, std::size_t first, long last) {
    const std::size_t end = last < 0 ? frames.size() : std::min(frames.size(), std::size_t(last));
    for (std::size_t f = first; f < end; ++f) {
        auto pose = unpack_pose(frames[f]);
        REACHDB_TRY(pose);
        if (project_to_limits(*pose)) frames[f] = pack_pose(*pose);
    }
    return {};
}

}  // namespace reachdb
