// The reachdb humanoid as a BVH clip and back (declared in exporters/bvh.hpp).
#include <cassert>
#include <cmath>

#include "core/text.hpp"
#include "exporters/bvh.hpp"
#include "exporters/bvh_rig.hpp"
#include "exporters/humanoid_rig.hpp"

namespace reachdb {

std::string_view root_offset_name(BvhRootOffset root_offset) {
    return root_offset == BvhRootOffset::kRest ? "rest" : "zero";
}

Result<BvhRootOffset> parse_root_offset(std::string_view name) {
    for (BvhRootOffset r : {BvhRootOffset::kZero, BvhRootOffset::kRest})
        if (name == root_offset_name(r)) return r;
    return Error{cat("unknown BVH root offset '", name, "': valid are zero, rest")};
}

BvhClip humanoid_clip(const Skeleton& skeleton, std::span<const Pose> poses, double fps,
                      BvhUnits units, BvhRootOffset root_offset) {
    assert(fps > 0);
    RigClip clip;
    clip.rig = humanoid_rig(skeleton);
    clip.fps = fps;
    for (const Pose& pose : poses) clip.frames.push_back(humanoid_rig_frame(skeleton, pose));
    return rig_bvh_clip(clip, units, root_offset);
}

Vec3 humanoid_rest_hips_m(const BvhClip& clip) {
    const Vec3 offset_m = clip.joints[kHips].offset * clip.metres_per_unit;
    if (!offset_m.isZero()) return offset_m;
    // The T-pose has every rotation identity: the toe tip is the sum of the
    // offsets down the leg.
    double toe_below_hips_m = 0;
    for (int j : {kLeftUpLeg, kLeftLeg, kLeftFoot, kLeftToeBase})
        toe_below_hips_m -= clip.joints[j].offset.y() * clip.metres_per_unit;
    if (const auto& toe = clip.joints[kLeftToeBase].end_site)
        toe_below_hips_m -= toe->y() * clip.metres_per_unit;
    return Vec3(0, toe_below_hips_m, 0);
}

Result<std::vector<Pose>> humanoid_poses(const BvhClip& clip) {
    if (clip.joints.size() != static_cast<size_t>(kJointCount))
        return unsupported_error(cat("BVH has ", clip.joints.size(), " joints: valid is the ",
                                     kJointCount, " joints of the reachdb humanoid"));
    for (int j = 0; j < kJointCount; ++j) {
        const BvhJoint& joint = clip.joints[j];
        if (joint.name != kJointNames[j])
            return unsupported_error(cat("BVH joint ", j, " is '", joint.name,
                                         "': the reachdb humanoid has '", kJointNames[j],
                                         "' there"));
        if (joint.parent != kJointParents[j]) {
            const std::string parent = joint.parent < 0 ? "none" : clip.joints[joint.parent].name;
            return unsupported_error(
                cat("BVH joint ", joint.name, " has parent ", parent, ": the reachdb humanoid has ",
                    kJointParents[j] < 0 ? "none" : kJointNames[kJointParents[j]]));
        }
        if (j != kHips)
            for (BvhChannel c : joint.channels)
                if (static_cast<int>(c) <= static_cast<int>(BvhChannel::kZposition))
                    return unsupported_error(cat("BVH joint ", joint.name, " has a ",
                                                 channel_name(c),
                                                 " channel: only the root (Hips) may move"));
    }
    std::vector<Pose> poses;
    poses.reserve(clip.frames.size());
    for (int f = 0; f < static_cast<int>(clip.frames.size()); ++f) {
        Pose pose;
        pose.root_ws = bvh_local_translation_m(clip, kHips, f);
        for (int j = 0; j < kJointCount; ++j)
            pose.local[j] = canonical(bvh_local_rotation(clip, j, f).normalized());
        poses.push_back(pose);
    }
    return poses;
}

Skeleton humanoid_skeleton_of(const BvhClip& clip) {
    Skeleton s = *make_skeleton(1.75);
    for (size_t i = 0; i < clip.joints.size(); ++i) {
        const int j = joint_index(clip.joints[i].name);
        if (j < 0) continue;
        s.offset_ls[j] = clip.joints[i].offset * clip.metres_per_unit;
        if (clip.joints[i].end_site)
            s.end_site_ls[j] = *clip.joints[i].end_site * clip.metres_per_unit;
    }
    s.offset_ls[kHips] = humanoid_rest_hips_m(clip);  // a root OFFSET 0 0 0 is no rest height
    return s;
}

double metres_per_unit_from_offsets(const BvhClip& clip, std::span<const Vec3> offsets_m) {
    // The file is in metres when its offsets read as metres match the stored
    // ones to this relative error (else it is in its parsed unit).
    constexpr double kUnitMatchRelTolerance = 1e-3;
    for (size_t i = 0; i < clip.joints.size() && i < offsets_m.size(); ++i) {
        const double file_units = clip.joints[i].offset.norm();
        if (file_units == 0) continue;
        return std::abs(offsets_m[i].norm() / file_units - 1.0) < kUnitMatchRelTolerance
                   ? 1.0
                   : clip.metres_per_unit;
    }
    return clip.metres_per_unit;
}

}  // namespace reachdb
