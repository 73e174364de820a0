#include "core/generate/whole_body_ik.hpp"

#include <algorithm>
#include <cmath>

#include "core/generate/clearance.hpp"
#include "core/joint_limits.hpp"
#include "core/text.hpp"

namespace reachdb {

namespace {
constexpr int kMaxCollisionRows = 2;
constexpr int kMaxRows = 10;  // 6 hand rows, 2 balance rows, up to 2 collision rows
using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, kActiveDofs, 0, kMaxRows, kActiveDofs>;
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;
using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxRows>;

ActiveConfig dof_weights(const IkOptions& o, double trunk_use) {
    const double trunk = std::clamp(trunk_use, o.min_trunk_use, 1.0);
    ActiveConfig w;
    w.segment<3>(kDofRoot).setConstant(o.pelvis_translation_weight * trunk);
    w.segment<3>(kDofHips).setConstant(o.pelvis_rotation_weight * trunk);
    w.segment<3>(kDofSpine).setConstant(o.spine_weight * trunk);
    w.segment<2>(kDofClavicle).setConstant(o.clavicle_weight);
    w.segment<3>(kDofShoulder).setConstant(o.arm_weight);
    w.segment<2>(kDofElbow).setConstant(o.arm_weight);
    w.segment<2>(kDofWrist).setConstant(o.arm_weight);
    return w;
}

bool is_ancestor_or_self(int ancestor, int joint) {
    for (; joint >= 0; joint = kJointParents[joint])
        if (joint == ancestor) return true;
    return false;
}

// d(point)/d(config) for a point moving with `joint` (world space). Leg
// joints are re-solved onto the planted feet, so their points count as still.
Eigen::Matrix<double, 3, kActiveDofs> point_jacobian(const ActiveConfig& q, const WorldPose& world,
                                                     int joint, const Vec3& point_ws) {
    Eigen::Matrix<double, 3, kActiveDofs> j = Eigen::Matrix<double, 3, kActiveDofs>::Zero();
    if (joint >= kLeftUpLeg) return j;
    j.block<3, 3>(0, kDofRoot).setIdentity();
    for (const DofGroup& g : kRotationGroups) {
        const EulerOrder& order = joint_limits(g.joints[0]).order;
        for (int k = 0; k < g.joint_count; ++k) {
            const int gj = g.joints[k];
            if (!is_ancestor_or_self(gj, joint)) continue;
            const int parent = kJointParents[gj];
            Quat r = parent < 0 ? Quat::Identity() : world.rotation_ws[parent];
            const Vec3 lever = point_ws - world.position_ws[gj];
            for (int i = 0; i < g.count; ++i) {
                j.col(g.first_dof + i) += (r * Vec3::Unit(order[i])).cross(lever);
                r = r * axis_rotation(order[i], q[g.first_dof + i]);
            }
        }
    }
    return j;
}

struct NearPair {
    double clearance_m;
    Vec3 point_a, point_b;  // closest axis points, world space
    int joint_a, joint_b;
};

// The nearest checked capsule pairs below the target clearance, nearest first.
int near_pairs(const ReachBody& body, const WorldPose& w, double target_m, int max_pairs,
               NearPair* out) {
    const CapsulesWs ws = capsules_ws(body.capsules, w);
    int n = 0;
    for (const auto& [i, k] : body.capsules.checked_pairs) {
        const Capsule& a = body.capsules.capsules[i];
        const Capsule& b = body.capsules.capsules[k];
        // Only pairs the active joints can move apart: one side above the legs.
        if (a.joint >= kLeftUpLeg && b.joint >= kLeftUpLeg) continue;
        if ((ws.centre[i] - ws.centre[k]).norm() - ws.bound_m[i] - ws.bound_m[k] >= target_m)
            continue;
        const auto [pa, pb] = segment_closest_points(ws.a[i], ws.b[i], ws.a[k], ws.b[k]);
        const double d = (pa - pb).norm() - a.radius_m - b.radius_m;
        if (d >= target_m) continue;
        int at;
        if (n < max_pairs) {
            at = n++;
        } else if (max_pairs > 0 && d < out[n - 1].clearance_m) {
            at = n - 1;
        } else {
            continue;
        }
        out[at] = {d, pa, pb, a.joint, b.joint};
        for (; at > 0 && out[at].clearance_m < out[at - 1].clearance_m; --at)
            std::swap(out[at], out[at - 1]);
    }
    return n;
}

// Columns of d(palm, hand rotation)/d(config), analytic: each Euler angle
// turns everything below it about its current world axis.
void hand_jacobian(const ActiveConfig& q, const WorldPose& world, const Vec3& palm_ws,
                   double rotation_scale, Jacobian& j) {
    j.setZero();
    j.block<3, 3>(0, kDofRoot).setIdentity();
    for (const DofGroup& g : kRotationGroups) {
        const EulerOrder& order = joint_limits(g.joints[0]).order;
        for (int k = 0; k < g.joint_count; ++k) {
            const int joint = g.joints[k];
            const int parent = kJointParents[joint];
            Quat r = parent < 0 ? Quat::Identity() : world.rotation_ws[parent];
            const Vec3 lever = palm_ws - world.position_ws[joint];
            for (int i = 0; i < g.count; ++i) {
                const Vec3 axis = r * Vec3::Unit(order[i]);
                j.block<3, 1>(0, g.first_dof + i) += axis.cross(lever);
                j.block<3, 1>(3, g.first_dof + i) += rotation_scale * axis;
                r = r * axis_rotation(order[i], q[g.first_dof + i]);
            }
        }
    }
}
}  // namespace

Status IkOptions::validate() const {
    auto positive = [](double v) { return std::isfinite(v) && v > 0; };
    if (!positive(position_tolerance_m) || !positive(rotation_tolerance_rad))
        return Error{cat("IK tolerances (", position_tolerance_m, " m, ", rotation_tolerance_rad,
                         " rad) must be positive")};
    if (max_iterations < 1 || max_iterations > 100000)
        return Error{
            cat("IK max_iterations ", max_iterations, " is out of range: valid is 1 to 100000")};
    for (double v : {damping_m, rotation_scale_m, max_step_rad, arm_weight, clavicle_weight,
                     spine_weight, pelvis_rotation_weight, pelvis_translation_weight})
        if (!positive(v))
            return Error{cat("IK gain or weight ", v, " must be positive and finite")};
    if (!std::isfinite(min_trunk_use) || min_trunk_use < 0 || min_trunk_use > 1)
        return Error{cat("IK min_trunk_use ", min_trunk_use, " is out of range: valid is 0 to 1")};
    if (!std::isfinite(null_space_gain) || null_space_gain < 0 || null_space_gain > 1)
        return Error{
            cat("IK null_space_gain ", null_space_gain, " is out of range: valid is 0 to 1")};
    if (max_collision_rows < 0 || max_collision_rows > kMaxCollisionRows)
        return Error{cat("IK max_collision_rows ", max_collision_rows,
                         " is out of range: valid is 0 to ", kMaxCollisionRows)};
    if (!std::isfinite(clearance_target_m) || clearance_target_m < 0)
        return Error{cat("IK clearance_target_m ", clearance_target_m, " must be >= 0")};
    if (!std::isfinite(leg_limit_tolerance_rad) || leg_limit_tolerance_rad < 0)
        return Error{cat("IK leg_limit_tolerance_rad ", leg_limit_tolerance_rad, " must be >= 0")};
    if (!std::isfinite(com_margin_m) || com_margin_m < 0)
        return Error{cat("IK com_margin_m ", com_margin_m, " must be >= 0")};
    if (!std::isfinite(leg_soft_zone_m) || leg_soft_zone_m < 0 || leg_soft_zone_m > 0.1)
        return Error{
            cat("IK leg_soft_zone_m ", leg_soft_zone_m, " is out of range: valid is 0 to 0.1 m")};
    return {};
}

HandError hand_error(const ReachBody& body, const WorldPose& world, const IkTarget& target) {
    HandError e;
    e.position_m = target.palm_ws - palm_position_ws(body.skeleton, world);
    const Quat d = canonical(target.hand_ws * palm_rotation_ws(world).conjugate());
    const Eigen::AngleAxisd aa(d);
    e.rotation_rad = aa.angle() * aa.axis();
    return e;
}

IkResult solve_whole_body_ik(const ReachBody& body, const IkTarget& target,
                             const ActiveConfig& seed, const ActiveConfig& comfort,
                             const IkOptions& o, int max_iterations) {
    if (max_iterations < 0) max_iterations = o.max_iterations;
    const ActiveConfig base_weights = dof_weights(o, target.trunk_use);
    IkResult res;
    ActiveConfig q = clamp_to_bounds(body, seed);
    double legs_now = leg_limit_violation_rad(body, q, o.leg_soft_zone_m);
    Eigen::Matrix<double, 2, kActiveDofs> com_jacobian;
    int com_age = -1;                // iterations since com_jacobian was computed, -1: never
    double window_error = INFINITY;  // error at the start of the current stall window
    Jacobian j;
    TaskVector e;
    for (int it = 0;; ++it) {
        const BodyState st = pose_body(body, q, o.leg_soft_zone_m);
        const HandError he = hand_error(body, st.world, target);
        const Vec3 com = centre_of_mass_ws(body.skeleton, st.world);
        const double margin = support_margin_m(body, com);
        res.config = q;
        res.position_error_m = he.position_m.norm();
        res.rotation_error_rad = he.rotation_rad.norm();
        res.com_margin_m = margin;
        res.iterations = it;
        res.converged = st.feet_planted && res.position_error_m <= o.position_tolerance_m &&
                        res.rotation_error_rad <= o.rotation_tolerance_rad;
        NearPair near[kMaxCollisionRows];
        int collisions = -1;  // not yet searched
        double depth_m = 0;   // how far the nearest pair is inside the clearance target
        if (o.require_clearance) {
            collisions =
                near_pairs(body, st.world, o.clearance_target_m, o.max_collision_rows, near);
            if (collisions > 0) depth_m = o.clearance_target_m - near[0].clearance_m;
            res.converged = res.converged && collisions == 0;
        }
        if (res.converged || it >= max_iterations) break;
        const double err =
            res.position_error_m + o.rotation_scale_m * res.rotation_error_rad + depth_m;
        // Stalled: the error has not dropped by kStallGain over kStallWindow iterations.
        constexpr int kStallWindow = 12;
        constexpr double kStallGain = 0.98;
        if (it % kStallWindow == 0) {
            if (it > 0 && err > kStallGain * window_error) break;
            window_error = err;
        }

        const bool balance = margin < o.com_margin_m;
        if (collisions < 0)
            collisions =
                near_pairs(body, st.world, o.clearance_target_m, o.max_collision_rows, near);
        const int rows = 6 + (balance ? 2 : 0) + collisions;
        j.resize(rows, kActiveDofs);
        e.resize(rows);
        j.setZero();
        Jacobian hand(6, kActiveDofs);
        hand_jacobian(q, st.world, palm_position_ws(body.skeleton, st.world), o.rotation_scale_m,
                      hand);
        j.topRows(6) = hand;
        e.head<3>() = he.position_m;
        e.segment<3>(3) = o.rotation_scale_m * he.rotation_rad;
        int row = 6;
        if (balance) {
            // Pull the COM floor projection to the support rectangle shrunk by the margin.
            const double inset = o.com_margin_m;
            const double x =
                std::clamp(com.x(), body.support_min_x + inset, body.support_max_x - inset);
            const double z =
                std::clamp(com.z(), body.support_min_z + inset, body.support_max_z - inset);
            e[row] = x - com.x();
            e[row + 1] = z - com.z();
            // Finite differences (the legs re-plant), refreshed every few
            // iterations: the COM Jacobian changes slowly and costs 18 poses.
            constexpr double kComStep = 1e-5;  // rad or m
            constexpr int kComRefresh = 4;     // iterations between refreshes
            if (com_age < 0 || com_age >= kComRefresh) {
                for (int k = 0; k < kActiveDofs; ++k) {
                    ActiveConfig qk = q;
                    qk[k] += kComStep;
                    const Vec3 ck = centre_of_mass_ws(body.skeleton,
                                                      pose_body(body, qk, o.leg_soft_zone_m).world);
                    com_jacobian(0, k) = (ck.x() - com.x()) / kComStep;
                    com_jacobian(1, k) = (ck.z() - com.z()) / kComStep;
                }
                com_age = 0;
            }
            ++com_age;
            j.middleRows<2>(row) = com_jacobian;
            row += 2;
        }
        for (int c = 0; c < collisions; ++c, ++row) {
            // Distance rows: move the closest points apart along their separation.
            const NearPair& p = near[c];
            constexpr double kCoincidentM = 1e-9;  // axes touching: no separation direction
            const Vec3 sep = p.point_a - p.point_b;
            const Vec3 n = sep.norm() > kCoincidentM ? Vec3(sep.normalized()) : Vec3(Vec3::UnitX());
            j.row(row) = n.transpose() * (point_jacobian(q, st.world, p.joint_a, p.point_a) -
                                          point_jacobian(q, st.world, p.joint_b, p.point_b));
            e[row] = o.clearance_target_m - p.clearance_m;
        }
        // Weighted DLS with an active set: DOFs pushed against a bound are frozen.
        ActiveConfig w = base_weights;
        ActiveConfig dq;
        // Damping lets part of the null-space pull leak into the task, which
        // would leave a standing error; fading the pull near the goal removes it.
        constexpr double kPullFadeM = 0.02;
        const ActiveConfig pull =
            o.null_space_gain * std::min(1.0, err / kPullFadeM) * (comfort - q);
        for (int pass = 0; pass < 3; ++pass) {
            TaskMatrix a = j * w.asDiagonal() * j.transpose();
            a.diagonal().array() += o.damping_m * o.damping_m;
            const Eigen::LDLT<TaskMatrix> ldlt(a);
            const ActiveConfig z = w.cwiseProduct(pull);
            const TaskVector y = ldlt.solve(e - j * z);
            dq = z + w.cwiseProduct(j.transpose() * y);
            bool changed = false;
            constexpr double kAtBound = 1e-9;  // rad or m: a DOF this close to a bound sits on it
            for (int k = 0; k < kActiveDofs; ++k) {
                if (w[k] == 0) continue;
                if ((q[k] <= body.lower[k] + kAtBound && dq[k] < 0) ||
                    (q[k] >= body.upper[k] - kAtBound && dq[k] > 0)) {
                    w[k] = 0;
                    changed = true;
                }
            }
            if (!changed) break;
        }
        const double largest = dq.cwiseAbs().maxCoeff();
        if (largest > o.max_step_rad) dq *= o.max_step_rad / largest;
        // Legs stay in range: shorten the pelvis part of a step that would break one.
        ActiveConfig next = clamp_to_bounds(body, q + dq);
        for (int halving = 0; halving < 4; ++halving) {
            const double legs = leg_limit_violation_rad(body, next, o.leg_soft_zone_m);
            if (legs <= o.leg_limit_tolerance_rad || legs <= legs_now) {
                legs_now = legs;
                break;
            }
            dq.head<6>() *= halving < 3 ? 0.5 : 0.0;
            next = clamp_to_bounds(body, q + dq);
        }
        q = next;
    }
    return res;
}

}  // namespace reachdb
