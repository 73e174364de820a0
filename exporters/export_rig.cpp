#include "exporters/export_rig.hpp"

#include <cmath>

#include "core/text.hpp"

namespace reachdb {

namespace {
// A stored quaternion is unit to float precision; a larger deviation means
// the pose was not normalised (unpack_pose renormalises within 1e-3).
constexpr double kUnitQuatTolerance = 1e-3;
}  // namespace

ExportRig make_export_rig(const Skeleton& skeleton, bool with_root_joint) {
    ExportRig rig;
    rig.has_root_joint = with_root_joint;
    if (with_root_joint) {
        rig.names.emplace_back(kRootJointName);
        rig.parents.push_back(-1);
        rig.rest_offset_m.push_back(Vec3::Zero());  // on the ground below the hips
        rig.rest_rotation.push_back(root_joint_rotation());
        rig.humanoid_joint.push_back(-1);
    }
    const int shift = with_root_joint ? 1 : 0;
    for (int j = 0; j < kJointCount; ++j) {
        rig.names.emplace_back(kJointNames[j]);
        const int parent = kJointParents[j];
        rig.parents.push_back(parent < 0 ? (with_root_joint ? 0 : -1) : parent + shift);
        // Below the turned root, the hips undo its turn so the T-pose stays the T-pose.
        const bool below_root = with_root_joint && parent < 0;
        const Quat undo = root_joint_rotation().conjugate();
        rig.rest_offset_m.push_back(below_root ? Vec3(undo * skeleton.offset_ls[j])
                                               : skeleton.offset_ls[j]);
        rig.rest_rotation.push_back(below_root ? undo : Quat::Identity());
        rig.humanoid_joint.push_back(j);
    }
    return rig;
}

RigFrame rig_frame(const ExportRig& rig, const Skeleton& skeleton, const Pose& pose) {
    RigFrame f;
    f.translation_m.resize(rig.names.size());
    f.rotation.resize(rig.names.size(), Quat::Identity());
    for (int r = 0; r < rig.joint_count(); ++r) {
        const int j = rig.humanoid_joint[r];
        if (j < 0) {
            // The root joint follows the hips' ground projection, without turning.
            f.translation_m[r] = Vec3(pose.root_ws.x(), 0, pose.root_ws.z());
            f.rotation[r] = root_joint_rotation();
            continue;
        }
        f.rotation[r] = pose.local[j];
        f.translation_m[r] = j == kHips ? pose.root_ws : skeleton.offset_ls[j];
        if (j == kHips && rig.has_root_joint) {
            // In the root's frame: the height only, and the hips' turn after undoing the root's.
            const Quat undo = root_joint_rotation().conjugate();
            f.translation_m[r] = undo * Vec3(0, pose.root_ws.y(), 0);
            f.rotation[r] = undo * pose.local[j];
        }
    }
    return f;
}

std::vector<Vec3> rig_world_positions(const ExportRig& rig, const RigFrame& frame) {
    std::vector<Vec3> position(rig.names.size());
    std::vector<Quat> rotation(rig.names.size());
    for (int r = 0; r < rig.joint_count(); ++r) {
        const int p = rig.parents[r];
        if (p < 0) {
            position[r] = frame.translation_m[r];
            rotation[r] = frame.rotation[r];
        } else {
            position[r] = position[p] + rotation[p] * frame.translation_m[r];
            rotation[r] = rotation[p] * frame.rotation[r];
        }
    }
    return position;
}

std::vector<Eigen::Isometry3d> rig_rest_world(const ExportRig& rig) {
    std::vector<Eigen::Isometry3d> world(rig.names.size());
    for (int r = 0; r < rig.joint_count(); ++r) {
        Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
        local.translate(rig.rest_offset_m[r]);
        local.rotate(rig.rest_rotation[r]);
        world[r] = rig.parents[r] < 0 ? local : world[rig.parents[r]] * local;
    }
    return world;
}

Quat root_joint_rotation() { return axis_rotation(0, kPi / 2); }

Status validate_clip(std::span<const Pose> frames, double fps) {
    if (!valid_fps(fps))
        return Error{cat("frame rate ", fps, " fps: valid is above 0 and at most ", kMaxFps)};
    if (frames.empty()) return Error{"clip has 0 frames: valid is at least 1"};
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const Pose& pose = frames[f];
        if (!pose.root_ws.allFinite())
            return Error{cat("frame ", f, ": root position is not finite")};
        for (int j = 0; j < kJointCount; ++j) {
            const Quat& q = pose.local[j];
            if (!q.coeffs().allFinite() || std::abs(q.norm() - 1) > kUnitQuatTolerance)
                return Error{cat("frame ", f, ", joint ", kJointNames[j], ": rotation (", q.w(),
                                 ", ", q.x(), ", ", q.y(), ", ", q.z(),
                                 ") is not a unit quaternion: valid is |q| = 1 within ",
                                 kUnitQuatTolerance)};
        }
    }
    return Status::success();
}

}  // namespace reachdb
