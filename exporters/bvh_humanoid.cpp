// The reachdb humanoid as a BVH clip and back (declared in exporters/bvh.hpp).
#include <cassert>
#include <cmath>

#include "core/euler.hpp"
#include "core/text.hpp"
#include "exporters/bvh.hpp"

namespace reachdb {

namespace {
// BVH's usual rotation order, "Zrotation Xrotation Yrotation": R = Rz Rx Ry.
constexpr EulerOrder kZxy = {2, 0, 1};
}  // namespace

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
    BvhClip clip;
    clip.metres_per_unit = metres_per_unit(units);
    clip.frame_time_s = 1.0 / fps;
    const double units_per_m = 1.0 / clip.metres_per_unit;
    for (int j = 0; j < kJointCount; ++j) {
        BvhJoint joint;
        joint.name = std::string(kJointNames[j]);
        joint.parent = kJointParents[j];
        joint.offset = skeleton.offset_ls[j] * units_per_m;
        if (joint.parent < 0) {
            if (root_offset == BvhRootOffset::kZero) joint.offset = Vec3::Zero();
            joint.channels = {BvhChannel::kXposition, BvhChannel::kYposition,
                              BvhChannel::kZposition};
        }
        joint.channels.insert(joint.channels.end(), {BvhChannel::kZrotation, BvhChannel::kXrotation,
                                                     BvhChannel::kYrotation});
        if (is_leaf(j)) joint.end_site = skeleton.end_site_ls[j] * units_per_m;
        clip.joints.push_back(std::move(joint));
    }
    std::array<EulerAngles, kJointCount> previous_rad;
    previous_rad.fill(EulerAngles::Zero());
    for (const Pose& pose : poses) {
        std::vector<double> values;
        values.reserve(3 + 3 * kJointCount);
        for (int a = 0; a < 3; ++a) values.push_back(pose.root_ws[a] * units_per_m);
        for (int j = 0; j < kJointCount; ++j) {
            // Nearest to the previous frame's angles: no 360-degree jumps.
            previous_rad[j] = euler_from_quat_near(pose.local[j], kZxy, previous_rad[j]);
            for (int a = 0; a < 3; ++a) values.push_back(rad_to_deg(previous_rad[j][a]));
        }
        clip.frames.push_back(std::move(values));
    }
    return clip;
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
