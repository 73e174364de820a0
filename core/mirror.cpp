#include "core/mirror.hpp"

namespace reachdb {

Vec3 mirror_point(const Vec3& p) { return Vec3(-p.x(), p.y(), p.z()); }

Quat mirror_rotation(const Quat& q) { return Quat(q.w(), q.x(), -q.y(), -q.z()); }

Pose mirror_pose(const Pose& pose) {
    Pose out;
    out.root_ws = mirror_point(pose.root_ws);
    for (int j = 0; j < kJointCount; ++j)
        out.local[kMirrorJoint[j]] = mirror_rotation(pose.local[j]);
    return out;
}

PoseVector mirror_pose(const PoseVector& pose) {
    // On the floats directly: negating entries is exact, so mirroring twice
    // gives the same bytes.
    PoseVector out;
    out[kPoseRootIndex + 0] = -pose[kPoseRootIndex + 0];
    out[kPoseRootIndex + 1] = pose[kPoseRootIndex + 1];
    out[kPoseRootIndex + 2] = pose[kPoseRootIndex + 2];
    for (int j = 0; j < kJointCount; ++j) {
        const float* q = &pose[joint_quat_index(j)];
        float* m = &out[joint_quat_index(kMirrorJoint[j])];
        m[0] = q[0];
        m[1] = q[1];
        m[2] = -q[2];
        m[3] = -q[3];
    }
    return out;
}

ReachParams mirror_params(const ReachParams& params) {
    ReachParams out = params;
    out.goal_ws = mirror_point(params.goal_ws);
    out.goal_rot = mirror_rotation(params.goal_rot);
    return out;
}

Motion mirror_motion(const Motion& motion) {
    Motion out = motion;
    out.hand = motion.hand == Hand::kRight ? Hand::kLeft : Hand::kRight;
    out.params = mirror_params(motion.params);
    for (PoseVector& k : out.keyframes) k = mirror_pose(k);
    for (PoseVector& f : out.frames) f = mirror_pose(f);
    return out;
}

}  // namespace reachdb
