#include "exporters/bvh_rig.hpp"

#include <functional>

#include "core/euler.hpp"

namespace reachdb {

namespace {
// BVH's usual rotation order, "Zrotation Xrotation Yrotation": R = Rz Rx Ry.
constexpr EulerOrder kZxy = {2, 0, 1};

// The rig's joints depth-first, each joint's children in rig order.
std::vector<int> depth_first(const ExportRig& rig) {
    std::vector<std::vector<int>> children(rig.names.size());
    std::vector<int> tops;
    for (int r = 0; r < rig.joint_count(); ++r)
        (rig.parents[r] < 0 ? tops : children[rig.parents[r]]).push_back(r);
    std::vector<int> order;
    const std::function<void(int)> visit = [&](int r) {
        order.push_back(r);
        for (int c : children[r]) visit(c);
    };
    for (int r : tops) visit(r);
    return order;
}
}  // namespace

RigClip bvh_rig_clip(const BvhClip& clip) {
    RigClip out;
    out.fps = 1.0 / clip.frame_time_s;
    for (const BvhJoint& j : clip.joints) {
        out.rig.names.push_back(j.name);
        out.rig.parents.push_back(j.parent);
        out.rig.rest_offset_m.push_back(j.offset * clip.metres_per_unit);
        out.rig.rest_rotation.push_back(Quat::Identity());
        out.rig.end_site_m.push_back(
            j.end_site ? std::optional<Vec3>(*j.end_site * clip.metres_per_unit) : std::nullopt);
    }
    const int n = static_cast<int>(clip.joints.size());
    for (int f = 0; f < static_cast<int>(clip.frames.size()); ++f) {
        RigFrame frame;
        for (int j = 0; j < n; ++j) {
            frame.translation_m.push_back(bvh_local_translation_m(clip, j, f));
            frame.rotation.push_back(bvh_local_rotation(clip, j, f).normalized());
        }
        out.frames.push_back(std::move(frame));
    }
    return out;
}

BvhClip rig_bvh_clip(const RigClip& clip, BvhUnits units, BvhRootOffset root_offset) {
    const ExportRig& rig = clip.rig;
    BvhClip out;
    out.metres_per_unit = metres_per_unit(units);
    out.frame_time_s = 1.0 / clip.fps;
    const double units_per_m = 1.0 / out.metres_per_unit;
    const std::vector<int> order = depth_first(rig);
    std::vector<int> bvh_index(rig.names.size());
    std::vector<bool> moves(rig.names.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
        const int r = order[i];
        bvh_index[r] = static_cast<int>(i);
        moves[r] = translation_animated(clip, r);
        BvhJoint joint;
        joint.name = rig.names[r];
        joint.parent = rig.parents[r] < 0 ? -1 : bvh_index[rig.parents[r]];
        joint.offset = rig.rest_offset_m[r] * units_per_m;
        if (joint.parent < 0 && root_offset == BvhRootOffset::kZero) joint.offset = Vec3::Zero();
        if (moves[r])
            joint.channels = {BvhChannel::kXposition, BvhChannel::kYposition,
                              BvhChannel::kZposition};
        joint.channels.insert(joint.channels.end(), {BvhChannel::kZrotation, BvhChannel::kXrotation,
                                                     BvhChannel::kYrotation});
        if (!rig.end_site_m.empty() && rig.end_site_m[r])
            joint.end_site = *rig.end_site_m[r] * units_per_m;
        out.joints.push_back(std::move(joint));
    }
    std::vector<EulerAngles> previous_rad(rig.names.size(), EulerAngles::Zero());
    for (const RigFrame& frame : clip.frames) {
        std::vector<double> values;
        for (int r : order) {
            if (moves[r])
                for (int a = 0; a < 3; ++a)
                    values.push_back(frame.translation_m[r][a] * units_per_m);
            // Nearest to the previous frame's angles: no 360-degree jumps.
            previous_rad[r] = euler_from_quat_near(frame.rotation[r], kZxy, previous_rad[r]);
            for (int a = 0; a < 3; ++a) values.push_back(rad_to_deg(previous_rad[r][a]));
        }
        out.frames.push_back(std::move(values));
    }
    return out;
}

}  // namespace reachdb
