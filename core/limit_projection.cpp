#include "core/limit_projection.hpp"

#include <cmath>
#include <optional>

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

// The leading angles of the order with a non-zero range, when every later
// one is zero-width (the clavicle, forearm and wrist: 2; knee and toe: 1);
// 3 otherwise.
int leading_free_angles(const JointLimits& l) {
    int free = 0;
    while (free < 3 && l.max_rad[free] > l.min_rad[free]) ++free;
    for (int i = free; i < 3; ++i)
        if (l.max_rad[i] > l.min_rad[i]) return 3;
    return free;
}

// The half angle h in [lo, hi] (an interval shorter than pi) that maximises
// |c0 cos h + c1 sin h| = |c| |cos(h - atan2(c1, c0))|: the peak, shifted by
// a half turn (the same rotation's other sign) into the interval, else the
// better end.
// A half angle is one of a rotation's two signs: h and h + pi are the same
// rotation. The one of h - pi, h, h + pi in [lo, hi], if any.
std::optional<double> half_angle_in(double h, double lo, double hi) {
    for (const double turned : {h - kPi, h, h + kPi})
        if (turned >= lo && turned <= hi) return turned;
    return std::nullopt;
}

double best_half_angle(const Eigen::Vector2d& c, double lo, double hi) {
    if (const auto peak = half_angle_in(std::atan2(c[1], c[0]), lo, hi)) return *peak;
    auto value = [&](double h) { return std::abs(c[0] * std::cos(h) + c[1] * std::sin(h)); };
    return value(lo) >= value(hi) ? lo : hi;
}

Eigen::Vector2d unit_at(double half_angle) { return {std::cos(half_angle), std::sin(half_angle)}; }

// Closed form for joints with one or two leading free angles. The range is
// r0(a0) r1(a1) C (C the zero-width angles' fixed rotation; a1 fixed too for
// one free angle), so with p = q C^-1 the nearest rotation maximises
// |<p, r0(a0) r1(a1)>|. In the basis (1, e0, e1, e0 x e1) of the axes,
// r0(a0) r1(a1) = (c0 c1, s0 c1, c0 s1, s0 s1) (ci, si: cosine and sine of
// ai / 2), so <p, r> = u^T M v with u = (c0, s0), v = (c1, s1). Without
// bounds the top singular pair of M is the maximum, and the only local
// maximum of |u^T M v| (the other singular pair is a saddle): inside the
// box it is the answer, else the answer lies on an edge, where the
// maximum over the other angle is a peak or a corner.
EulerAngles nearest_free_angles(const JointLimits& l, int free, const Quat& q) {
    EulerAngles a = l.min_rad;
    Quat fixed = Quat::Identity();
    for (int i = free; i < 3; ++i) fixed = fixed * axis_rotation(l.order[i], l.min_rad[i]);
    const Quat p = q * fixed.conjugate();
    const Vec3 e0 = Vec3::Unit(l.order[0]), e1 = Vec3::Unit(l.order[1]);
    const Vec3 v = p.vec();
    const double lo0 = 0.5 * l.min_rad[0], hi0 = 0.5 * l.max_rad[0];
    if (free == 0) return a;  // a single rotation is in range
    if (free == 1) {
        a[0] = 2 * best_half_angle({p.w(), v.dot(e0)}, lo0, hi0);
        return a;
    }
    Eigen::Matrix2d m;
    m << p.w(), v.dot(e1), v.dot(e0), v.dot(e0.cross(e1));
    const double lo1 = 0.5 * l.min_rad[1], hi1 = 0.5 * l.max_rad[1];
    // The top right singular vector: the top eigenvector of M^T M.
    const Eigen::Matrix2d s = m.transpose() * m;
    const double top1 = 0.5 * std::atan2(2 * s(0, 1), s(0, 0) - s(1, 1));
    const Eigen::Vector2d mv = m * unit_at(top1);
    const auto h0 = half_angle_in(std::atan2(mv[1], mv[0]), lo0, hi0);
    const auto h1 = half_angle_in(top1, lo1, hi1);
    if (h0 && h1) {
        a[0] = 2 * *h0;
        a[1] = 2 * *h1;
        return a;
    }
    double best = -1;
    auto consider = [&](double c0, double c1) {
        const double f = std::abs(unit_at(c0).dot(m * unit_at(c1)));
        if (f <= best) return;
        best = f;
        a[0] = 2 * c0;
        a[1] = 2 * c1;
    };
    for (const double c0 : {lo0, hi0})
        consider(c0, best_half_angle(m.transpose() * unit_at(c0), lo1, hi1));
    for (const double c1 : {lo1, hi1}) consider(best_half_angle(m * unit_at(c1), lo0, hi0), c1);
    return a;
}
}  // namespace

Quat nearest_in_range(int joint, const Quat& local) {
    const JointLimits& l = joint_limits(joint);
    const Quat q = local.normalized();
    if (const int free = leading_free_angles(l); free < 3)
        return canonical(quat_from_euler(nearest_free_angles(l, free, q), l.order));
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
        if (principal_angles_in_box(j, pose.local[j], kInsideToleranceRad)) return;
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
        REACHDB_ASSIGN_OR_RETURN(auto pose, unpack_pose(frames[f]));
        if (project_to_limits(pose, joints)) frames[f] = pack_pose(pose);
    }
    return {};
}

}  // namespace reachdb
