#include "exporters/humanoid_rig.hpp"

#include <cmath>

#include "core/motion.hpp"
#include "core/text.hpp"
#include "exporters/body_mesh.hpp"

namespace reachdb {

namespace {
// A stored quaternion is unit to float precision; a larger deviation means
// the pose was not normalised (unpack_pose renormalises within 1e-3).
constexpr double kUnitQuatTolerance = 1e-3;
}  // namespace

ExportRig humanoid_rig(const Skeleton& skeleton) {
    ExportRig rig;
    for (int j = 0; j < kJointCount; ++j) {
        rig.names.emplace_back(kJointNames[j]);
        rig.parents.push_back(kJointParents[j]);
        rig.rest_offset_m.push_back(skeleton.offset_ls[j]);
        rig.rest_rotation.push_back(Quat::Identity());
        rig.end_site_m.push_back(is_leaf(j) ? std::optional(skeleton.end_site_ls[j])
                                            : std::nullopt);
    }
    return rig;
}

RigFrame humanoid_rig_frame(const Skeleton& skeleton, const Pose& pose) {
    RigFrame f;
    for (int j = 0; j < kJointCount; ++j) {
        f.translation_m.push_back(j == kHips ? pose.root_ws : skeleton.offset_ls[j]);
        f.rotation.push_back(pose.local[j]);
    }
    return f;
}

SkinnedMesh humanoid_body_mesh(const Skeleton& skeleton) {
    const BodyMesh body = make_body_mesh(skeleton);
    SkinnedMesh mesh;
    mesh.position_m = body.vertex_ws;
    mesh.faces = body.faces;
    for (int j : body.vertex_joint) {
        mesh.joint.push_back({j, 0, 0, 0});
        mesh.weight.push_back({1, 0, 0, 0});
    }
    return mesh;
}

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

Result<RigClip> humanoid_rig_clip(const Skeleton& skeleton, std::span<const Pose> frames,
                                  double fps, bool with_mesh) {
    REACHDB_TRY(validate_clip(frames, fps));
    RigClip clip;
    clip.rig = humanoid_rig(skeleton);
    clip.fps = fps;
    for (const Pose& pose : frames) clip.frames.push_back(humanoid_rig_frame(skeleton, pose));
    if (with_mesh) clip.mesh = humanoid_body_mesh(skeleton);
    return clip;
}

}  // namespace reachdb
