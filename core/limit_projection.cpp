#include "core/limit_projection.hpp"

#include <cmath>

#include "core/joint_limits.hpp"

namespace reachdb {

namespace {
// Fast path: the principal decomposition inside the box is inside the range.
// Joints with a zero-width angle (clavicle, forearm and wrist twist, knee and
// toe) almost never pass it and are projected, which leaves them on the range.
// Float rounding of a stored unit quaternion (~1e-7 per component) puts a
// zero-width angle a few 1e-7 rad off its bound: that counts as inside,
// far below the 0.1 degree (1.7e-3 rad) reachdb eval counts as a violation.
constexpr double kInsideToleranceRad = 1e-6;

bool inside(int joint, const Quat& q) {
    const JointLimits& l = joint_limits(joint);
    const EulerAngles a = euler_from_quat(q, l.order);
    return (a.array() >= l.min_rad.array() - kInsideToleranceRad).all() &&
           (a.array() <= l.max_rad.array() + kInsideToleranceRad).all();
}

Vec3 rotation_vector(const Quat& q) {
    const Eigen::AngleAxisd aa(canonical(q));
    return aa.angle() * aa.axis();
}

// Projected Gauss-Newton from the clamped start angles: with R = R0 R1 R2,
// a change da turns R by J da in its own frame, J = [(R1 R2)^T e0, R2^T e1,
// e2]; angles on a bound the step pushes past are held (active set). The
// nearest iterate is kept in `best` (with its distance `best_rad`).
void descend(const JointLimits& l, const Quat& q, EulerAngles a, EulerAngles& best,
             double& best_rad) {
    constexpr int kMaxIterations = 12;
    constexpr double kDoneRad = 1e-8;    // step below this: converged (10x under float rounding)
    constexpr double kDamping2 = 1e-10;  // keeps J^T J invertible at the lock itself
    constexpr double kOnBoundRad = 1e-12;
    a = a.cwiseMax(l.min_rad).cwiseMin(l.max_rad);
    for (int it = 0;; ++it) {
        const Quat r2 = axis_rotation(l.order[2], a[2]);
        const Quat r12 = axis_rotation(l.order[1], a[1]) * r2;
        const Quat r = axis_rotation(l.order[0], a[0]) * r12;
        const Vec3 e = rotation_vector(r.conjugate() * q);
        if (e.norm() < best_rad) {
            best_rad = e.norm();
            best = a;
        }
        if (it == kMaxIterations) break;
        Mat3 j;
        j.col(0) = r12.conjugate() * Vec3::Unit(l.order[0]);
        j.col(1) = r2.conjugate() * Vec3::Unit(l.order[1]);
        j.col(2) = Vec3::Unit(l.order[2]);
        std::array<bool, 3> free;
        for (int i = 0; i < 3; ++i) free[i] = l.max_rad[i] > l.min_rad[i];
        EulerAngles da = EulerAngles::Zero();
        for (int pass = 0; pass < 3; ++pass) {
            Mat3 h = j.transpose() * j;
            Vec3 g = j.transpose() * e;
            for (int i = 0; i < 3; ++i) {
                h(i, i) += kDamping2;
                if (free[i]) continue;
                h.row(i).setZero();
                h.col(i).setZero();
                h(i, i) = 1;
                g[i] = 0;
            }
            da = h.ldlt().solve(g);
            bool changed = false;
            for (int i = 0; i < 3; ++i)
                if (free[i] && ((a[i] <= l.min_rad[i] + kOnBoundRad && da[i] < 0) ||
                                (a[i] >= l.max_rad[i] - kOnBoundRad && da[i] > 0))) {
                    free[i] = false;
                    changed = true;
                }
            if (!changed) break;
        }
        a = (a + da).cwiseMax(l.min_rad).cwiseMin(l.max_rad);
        if (da.norm() < kDoneRad) break;
    }
}
}  // namespace

Quat nearest_in_range(int joint, const Quat& local) {
    const JointLimits& l = joint_limits(joint);
    const Quat q = local.normalized();
    // Near the lock the nearer in-range rotation may lie on the other
    // equivalent triple's side: descend from both there. Elsewhere the
    // other triple's middle angle is beyond +-90 degrees, out of every range.
    // (Clamping alone away from the lock would be cheaper, but switching
    // between it and the descent at a threshold turns the forearm by degrees
    // in one frame.)
    constexpr double kNearLockCos = 0.5;  // middle angle beyond 60 degrees
    const EulerAngles first = angles_nearest_range(joint, q);
    EulerAngles best = first;
    double best_rad = INFINITY;
    descend(l, q, first, best, best_rad);
    if (std::abs(std::cos(first[1])) < kNearLockCos) {
        const auto [s0, s1] = euler_solutions_near(q, l.order, 0.5 * (l.min_rad + l.max_rad));
        descend(l, q, (s0 - first).norm() > (s1 - first).norm() ? s0 : s1, best, best_rad);
    }
    return canonical(quat_from_euler(best, l.order));
}

bool project_to_limits(Pose& pose, std::span<const int> joints) {
    bool changed = false;
    auto project = [&](int j) {
        if (inside(j, pose.local[j])) return;
        pose.local[j] = nearest_in_range(j, pose.local[j]);
        changed = true;
    };
    if (joints.empty())
        for (int j = 0; j < kJointCount; ++j) project(j);
    else
        for (int j : joints) project(j);
    return changed;
}

Status project_frames_to_limits(std::vector<PoseVector>& frames, std::size_t first, long last,
                                std::span<const int> joints) {
    const std::size_t end = last < 0 ? frames.size() : std::min(frames.size(), std::size_t(last));
    for (std::size_t f = first; f < end; ++f) {
        auto pose = unpack_pose(frames[f]);
        REACHDB_TRY(pose);
        if (project_to_limits(*pose, joints)) frames[f] = pack_pose(*pose);
    }
    return {};
}

}  // namespace reachdb
