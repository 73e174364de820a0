#include <algorithm>
#include <cmath>

#include "core/generate/skeleton_body.hpp"
#include "core/generate/two_bone_ik.hpp"
#include "core/joint_limits.hpp"
#include "core/postures.hpp"
#include "core/text.hpp"

namespace reachdb {

namespace {
constexpr int kLegs[2][4] = {{kLeftUpLeg, kLeftLeg, kLeftFoot, kLeftToeBase},
                             {kRightUpLeg, kRightLeg, kRightFoot, kRightToeBase}};
// Foot width, Drillis & Contini via Winter Fig. 4.1.
constexpr double kFootWidthH = 0.055;

Quat frame_from_axes(const Vec3& x, const Vec3& y, const Vec3& z) {
    Mat3 m;
    m.col(0) = x;
    m.col(1) = y;
    m.col(2) = z;
    return Quat(m);
}
}  // namespace

Status PelvisTravel::validate() const {
    for (double v : {sideways_h, drop_h, back_h, forward_h})
        if (!std::isfinite(v) || v < 0 || v > 0.3)
            return Error{cat("pelvis travel ", v,
                             " (fraction of height) is out of range: valid is 0 to 0.3")};
    return {};
}

Result<ReachBody> make_reach_body(double height_m, const PelvisTravel& travel) {
    REACHDB_ASSIGN_OR_RETURN(auto skeleton, make_skeleton(height_m));
    return make_reach_body(skeleton, travel);
}

Result<ReachBody> make_reach_body(const Skeleton& skeleton, const PelvisTravel& travel) {
    REACHDB_TRY(travel.validate());
    ReachBody b;
    b.skeleton = skeleton;
    const Skeleton& s = b.skeleton;
    const double h = s.height_m;
    b.capsules = make_body_capsules(s);
    b.standing = standing_pose(s);
    b.standing_world = forward_kinematics(s, b.standing);
    for (int leg = 0; leg < 2; ++leg) {
        b.ankle_ws[leg] = b.standing_world.position_ws[kLegs[leg][2]];
        b.foot_ws[leg] = b.standing_world.rotation_ws[kLegs[leg][2]];
    }
    b.thigh_m = s.offset_ls[kLeftLeg].norm();
    b.shank_m = s.offset_ls[kLeftFoot].norm();

    b.standing_config.setZero();
    b.lower.setZero();
    b.upper.setZero();
    b.lower.segment<3>(kDofRoot) = Vec3(-travel.sideways_h, -travel.drop_h, -travel.back_h) * h;
    b.upper.segment<3>(kDofRoot) = Vec3(travel.sideways_h, 0, travel.forward_h) * h;
    for (const DofGroup& g : kRotationGroups) {
        const JointLimits& l = joint_limits(g.joints[0]);
        const EulerAngles a =
            euler_from_quat_near(b.standing.local[g.joints[0]], l.order, EulerAngles::Zero());
        for (int i = 0; i < g.count; ++i) {
            b.standing_config[g.first_dof + i] = a[i];
            b.lower[g.first_dof + i] = l.min_rad[i];
            b.upper[g.first_dof + i] = l.max_rad[i];
        }
    }
    // Both feet flat: heel to toe tip, half a foot width either side of the ankle.
    const auto contacts = foot_contacts_ws(b, b.standing_world);
    const double half_width = 0.5 * kFootWidthH * h;
    b.support_min_x = std::min(contacts[0].x(), contacts[2].x()) - half_width;
    b.support_max_x = std::max(contacts[0].x(), contacts[2].x()) + half_width;
    b.support_min_z = std::min(contacts[0].z(), contacts[2].z());
    b.support_max_z = std::max(contacts[1].z(), contacts[3].z());
    return b;
}

ActiveConfig clamp_to_bounds(const ReachBody& body, const ActiveConfig& config) {
    return config.cwiseMax(body.lower).cwiseMin(body.upper);
}

bool plant_legs(const ReachBody& body, Pose& p, double soft_zone_m) {
    const Skeleton& s = body.skeleton;
    const Quat& hips_ws = p.local[kHips];
    const double leg_m = body.thigh_m + body.shank_m;
    bool planted = true;
    double drop = 0;
    std::array<Vec3, 2> hip_ws;
    for (int leg = 0; leg < 2; ++leg) {
        hip_ws[leg] = p.root_ws + hips_ws * s.offset_ls[kLegs[leg][0]];
        const Vec3 v = hip_ws[leg] - body.ankle_ws[leg];
        // Hard: the leg extends up to its full length. Soft: past leg_m -
        // soft_zone_m the extension nears leg_m - soft_zone_m / 4
        // exponentially (C1 at the onset, which is its own fixed point), so
        // the knee follows the pelvis height smoothly, not as sqrt(drop),
        // and never locks straight.
        double extension_m = leg_m;
        if (soft_zone_m > 0) {
            const double d = v.norm(), onset_m = leg_m - soft_zone_m;
            const double zone_m = 0.75 * soft_zone_m;
            extension_m =
                d <= onset_m ? d : onset_m + zone_m - zone_m * std::exp(-(d - onset_m) / zone_m);
        }
        const double reach2 = extension_m * extension_m - v.x() * v.x() - v.z() * v.z();
        if (reach2 <= 0) {
            planted = false;
            continue;
        }
        drop = std::max(drop, v.y() - std::sqrt(reach2));
    }
    p.root_ws.y() -= drop;
    for (int leg = 0; leg < 2; ++leg) {
        const int up = kLegs[leg][0], knee = kLegs[leg][1], foot = kLegs[leg][2];
        const Vec3 hip = hip_ws[leg] - Vec3(0, drop, 0);
        const Vec3 pole = body.foot_ws[leg] * Vec3::UnitZ();  // knees over the toes
        const TwoBoneResult r =
            solve_two_bone({hip, body.ankle_ws[leg], pole, body.thigh_m, body.shank_m});
        planted = planted && r.reached;
        const Vec3 u = (r.end_ws - hip).normalized();
        const Vec3 hinge = (-u).cross(r.side_ws).normalized();  // knee flexion axis, +X at rest
        const Vec3 thigh_y = (hip - r.mid_ws).normalized();
        const Vec3 shank_y = (r.mid_ws - r.end_ws).normalized();
        const Quat thigh_ws = frame_from_axes(hinge, thigh_y, hinge.cross(thigh_y));
        const Quat shank_ws = frame_from_axes(hinge, shank_y, hinge.cross(shank_y));
        p.local[up] = (hips_ws.conjugate() * thigh_ws).normalized();
        p.local[knee] = (thigh_ws.conjugate() * shank_ws).normalized();
        p.local[foot] = (shank_ws.conjugate() * body.foot_ws[leg]).normalized();
    }
    return planted;
}

double leg_limit_excess_rad(const Pose& p) {
    double worst = 0;
    for (const auto& leg : kLegs)
        for (int k = 0; k < 3; ++k) {
            // Fast path: the principal Euler decomposition inside the box
            // means no violation; otherwise ask for the exact excess.
            if (principal_angles_in_box(leg[k], p.local[leg[k]])) continue;
            worst = std::max(worst, limit_violation_rad(leg[k], p.local[leg[k]]));
        }
    return worst;
}

namespace {
void set_active_joints(const ReachBody& body, const ActiveConfig& q, Pose& p) {
    p.root_ws = body.standing.root_ws + q.segment<3>(kDofRoot);
    for (const DofGroup& g : kRotationGroups) {
        const JointLimits& l = joint_limits(g.joints[0]);
        EulerAngles a = EulerAngles::Zero();
        for (int i = 0; i < g.count; ++i) a[i] = q[g.first_dof + i];
        const Quat r = quat_from_euler(a, l.order);
        for (int k = 0; k < g.joint_count; ++k) p.local[g.joints[k]] = r;
    }
}
}  // namespace

BodyState pose_body(const ReachBody& body, const ActiveConfig& q, double soft_zone_m) {
    BodyState st;
    st.pose = body.standing;
    set_active_joints(body, q, st.pose);
    st.feet_planted = plant_legs(body, st.pose, soft_zone_m);
    st.world = forward_kinematics(body.skeleton, st.pose);
    return st;
}

double leg_limit_violation_rad(const ReachBody& body, const ActiveConfig& q, double soft_zone_m) {
    Pose p = body.standing;
    p.root_ws = body.standing.root_ws + q.segment<3>(kDofRoot);
    p.local[kHips] = quat_from_euler(q.segment<3>(kDofHips), joint_limits(kHips).order);
    return plant_legs(body, p, soft_zone_m) ? leg_limit_excess_rad(p) : INFINITY;
}

double support_margin_m(const ReachBody& b, const Vec3& com_ws) {
    return std::min({com_ws.x() - b.support_min_x, b.support_max_x - com_ws.x(),
                     com_ws.z() - b.support_min_z, b.support_max_z - com_ws.z()});
}

std::array<Vec3, 4> foot_contacts_ws(const ReachBody& body, const WorldPose& world) {
    const Skeleton& s = body.skeleton;
    return {to_world(world, kLeftFoot, s.heel_ls), to_world(world, kLeftFoot, s.toe_tip_ls),
            to_world(world, kRightFoot, s.heel_ls), to_world(world, kRightFoot, s.toe_tip_ls)};
}

}  // namespace reachdb
