#include "core/pose.hpp"

#include <cmath>

#include "core/text.hpp"

namespace reachdb {

namespace {
// A stored quaternion may drift from unit length by float rounding and
// interpolation; beyond this it is not a rotation.
constexpr double kUnitTolerance = 1e-2;

void put_quat(float* out, const Quat& q) {
    const Quat c = canonical(q.normalized());
    out[0] = static_cast<float>(c.w());
    out[1] = static_cast<float>(c.x());
    out[2] = static_cast<float>(c.y());
    out[3] = static_cast<float>(c.z());
}
}  // namespace

PoseVector pack_pose(const Pose& pose) {
    PoseVector v;
    for (int a = 0; a < 3; ++a) v[kPoseRootIndex + a] = static_cast<float>(pose.root_ws[a]);
    for (int j = 0; j < kJointCount; ++j) put_quat(&v[joint_quat_index(j)], pose.local[j]);
    return v;
}

Result<Pose> unpack_pose(std::span<const float> v) {
    if (v.size() != kPoseDims)
        return Error{cat("pose vector has ", v.size(), " entries: valid is ", kPoseDims)};
    for (size_t i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i])) return Error{cat("pose vector entry ", i, " is not finite")};
    Pose pose;
    pose.root_ws = Vec3(v[0], v[1], v[2]);
    for (int j = 0; j < kJointCount; ++j) {
        const float* q = &v[joint_quat_index(j)];
        Quat rotation(q[0], q[1], q[2], q[3]);
        const double norm = rotation.norm();
        if (std::abs(norm - 1.0) > kUnitTolerance)
            return Error{cat("pose vector quaternion of joint ", kJointNames[j], " has length ",
                             norm, ": valid is 1 +- ", kUnitTolerance)};
        pose.local[j] = rotation.normalized();
    }
    return pose;
}

Status ReachParams::validate() const {
    if (!std::isfinite(height_m) || height_m < kMinHeightM || height_m > kMaxHeightM)
        return Error{cat("body height ", height_m, " m is out of range: valid is ", kMinHeightM,
                         " to ", kMaxHeightM, " m")};
    if (!std::isfinite(velocity_mps) || velocity_mps < kMinSpeedMps || velocity_mps > kMaxSpeedMps)
        return Error{cat("reach velocity ", velocity_mps, " m/s is out of range: valid is ",
                         kMinSpeedMps, " to ", kMaxSpeedMps, " m/s")};
    if (!goal_ws.allFinite())
        return Error{cat("goal position (", goal_ws.transpose(), ") is not finite")};
    const Eigen::Vector4d q = goal_rot.coeffs();
    if (!q.allFinite() || std::abs(q.norm() - 1.0) > kUnitTolerance)
        return Error{cat("goal rotation (w ", goal_rot.w(), ", x ", goal_rot.x(), ", y ",
                         goal_rot.y(), ", z ", goal_rot.z(), ") is not a unit quaternion")};
    return {};
}

NetworkInput pack_network_input(const PoseVector& pose, const ReachParams& p) {
    NetworkInput in;
    std::copy(pose.begin(), pose.end(), in.begin());
    in[kInputHeightIndex] = static_cast<float>(p.height_m);
    in[kInputSpeedIndex] = static_cast<float>(p.velocity_mps);
    for (int a = 0; a < 3; ++a) in[kInputGoalPosIndex + a] = static_cast<float>(p.goal_ws[a]);
    put_quat(&in[kInputGoalRotIndex], p.goal_rot);
    return in;
}

}  // namespace reachdb
