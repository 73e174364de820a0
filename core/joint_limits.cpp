#include "core/joint_limits.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace reachdb {

namespace {
constexpr int X = 0, Y = 1, Z = 2;

struct Range {
    double min_deg, max_deg;
};
struct LimitsDeg {
    EulerOrder order;
    std::array<Range, 3> range;
};

// Right side and midline; the left side is mirrored. Signs follow the T-pose
// frames: the right arm points along -X, the legs along -Y, the feet along +Z.
// The thoracolumbar and cervical ranges are shared equally by the joints of
// each chain (three spine joints; neck and head).
LimitsDeg right_or_midline_limits(int joint) {
    switch (joint) {
        // The pelvis relative to the planted feet, bounded in practice by the
        // hip ranges through the leg IK: yaw, forward pitch, roll.
        case kHips:
            return {{Y, X, Z}, {{{-45, 45}, {-20, 70}, {-25, 25}}}};
        // Flexion 80 / extension 25 about X, lateral flexion 35 about Z,
        // rotation 45 about Y, each split in three.
        case kSpine:
        case kSpine1:
        case kSpine2:
            return {{X, Z, Y}, {{{-25.0 / 3, 80.0 / 3}, {-35.0 / 3, 35.0 / 3}, {-15, 15}}}};
        // Cervical: flexion/extension 45, lateral 45, rotation 60, split in two.
        case kNeck:
        case kHead:
            return {{X, Z, Y}, {{{-22.5, 22.5}, {-22.5, 22.5}, {-30, 30}}}};
        // Sternoclavicular: protraction (+Y) / retraction, elevation (-Z).
        case kRightShoulder:
            return {{Y, Z, X}, {{{-20, 25}, {-40, 10}, {0, 0}}}};
        // Shoulder: horizontal flexion (+Y, arm forward), elevation (-Z up,
        // +Z down to the side), axial rotation about the arm (X).
        case kRightArm:
            return {{Y, Z, X}, {{{-45, 130}, {-90, 100}, {-90, 70}}}};
        // Elbow flexion 150 (+Y brings the forearm forward), forearm
        // pronation / supination 80 each about its axis.
        case kRightForeArm:
            return {{Y, X, Z}, {{{0, 150}, {-80, 80}, {0, 0}}}};
        // Wrist flexion 80 (+Z, toward the palm) / extension 70, radial
        // deviation 20 (+Y, toward the thumb) / ulnar 30.
        case kRightHand:
            return {{Z, Y, X}, {{{-70, 80}, {-30, 20}, {0, 0}}}};
        // Hip: flexion 120 (-X, thigh forward) / extension 30, abduction 45
        // (-Z for the right leg) / adduction 30, rotation 45 each way.
        case kRightUpLeg:
            return {{X, Z, Y}, {{{-120, 30}, {-45, 30}, {-45, 45}}}};
        // Knee flexion 135 (+X, shank backward).
        case kRightLeg:
            return {{X, Y, Z}, {{{0, 135}, {0, 0}, {0, 0}}}};
        // Ankle: dorsiflexion 20 (-X, toes up) / plantar flexion 50; inversion
        // and eversion (about Z) 20 each and 10 of rotation: estimates, the
        // AAOS table has no subtalar entry.
        case kRightFoot:
            return {{X, Z, Y}, {{{-20, 50}, {-20, 20}, {-10, 10}}}};
        // Toe (metatarsophalangeal) extension (-X) 60 / flexion 30.
        case kRightToeBase:
            return {{X, Y, Z}, {{{-60, 30}, {0, 0}, {0, 0}}}};
    }
    return {};
}

bool is_left(int joint) {
    return (joint >= kLeftShoulder && joint <= kLeftHand) ||
           (joint >= kLeftUpLeg && joint <= kLeftToeBase);
}

JointLimits build(int joint) {
    const bool left = is_left(joint);
    const LimitsDeg d = right_or_midline_limits(left ? kMirrorJoint[joint] : joint);
    JointLimits l;
    l.order = d.order;
    for (int a = 0; a < 3; ++a) {
        Range r = d.range[a];
        // Mirroring across x = 0 keeps angles about X and negates those about Y and Z.
        if (left && d.order[a] != X) r = {-r.max_deg, -r.min_deg};
        l.min_rad[a] = deg_to_rad(r.min_deg);
        l.max_rad[a] = deg_to_rad(r.max_deg);
    }
    return l;
}

const std::array<JointLimits, kJointCount>& all_limits() {
    static const auto table = [] {
        std::array<JointLimits, kJointCount> t;
        for (int j = 0; j < kJointCount; ++j) t[j] = build(j);
        return t;
    }();
    return table;
}

double violation(const JointLimits& l, const EulerAngles& a) {
    double worst = 0;
    for (int i = 0; i < 3; ++i) worst = std::max({worst, l.min_rad[i] - a[i], a[i] - l.max_rad[i]});
    return worst;
}

// Near gimbal lock (middle angle at +-90 degrees) only a[0] + k a[2] is
// defined, k = +-1; share it between the two so both fit their ranges.
EulerAngles redistribute_at_lock(const JointLimits& l, const Quat& q, EulerAngles a) {
    constexpr double kLockCos = 1e-3;  // |cos a[1]| below this counts as locked
    if (std::abs(std::cos(a[1])) > kLockCos) return a;
    constexpr double kProbe = 0.1;
    const EulerAngles probe(a[0] + kProbe, a[1], a[2] - kProbe);
    const double k = quat_from_euler(probe, l.order).angularDistance(q) < 1e-2 ? 1.0 : -1.0;
    const double sum = a[0] + k * a[2];
    // Choose a[2] in its range so that a[0] = sum - k a[2] is as close to its range as can be.
    double best_violation = INFINITY;
    EulerAngles best = a;
    for (double a2 :
         {l.min_rad[2], l.max_rad[2], k * (sum - l.min_rad[0]), k * (sum - l.max_rad[0])}) {
        const EulerAngles c(sum - k * std::clamp(a2, l.min_rad[2], l.max_rad[2]), a[1],
                            std::clamp(a2, l.min_rad[2], l.max_rad[2]));
        if (const double v = violation(l, c); v < best_violation) {
            best_violation = v;
            best = c;
        }
    }
    return best;
}

// Of the equivalent angle triples, the one least outside the range.
EulerAngles angles_nearest_range(const JointLimits& l, const Quat& q) {
    auto [a, b] = euler_solutions_near(q, l.order, 0.5 * (l.min_rad + l.max_rad));
    a = redistribute_at_lock(l, q, a);
    b = redistribute_at_lock(l, q, b);
    return violation(l, a) <= violation(l, b) ? a : b;
}
// Whether a local rotation's principal Euler angles (euler_from_quat) lie
// inside its joint's box by a clear margin, decided from the rotation matrix
// without trigonometry: the middle angle is asin(s), monotonic, so compare s
// with the sines of its bounds; an outer angle is atan2(y, x), inside a
// sector narrower than pi (every joint's are) when (x, y) is on the inner
// side of both bounding directions. False means "not sure", never "outside":
// the caller then decomposes exactly, so the decision is euler_from_quat's
// wherever it is taken here (the three inverse trigonometric calls of every
// joint in every frame were the largest part of the metrics).
class ClearlyInsideLimits {
  public:
    ClearlyInsideLimits() {
        for (int j = 0; j < kJointCount; ++j) {
            const JointLimits& l = joint_limits(j);
            Box& b = boxes_[std::size_t(j)];
            const int i = l.order[0], jj = l.order[1], k = l.order[2];
            b.i = i, b.j = jj, b.k = k;
            b.sign = ((jj - i + 3) % 3 == 1) ? 1.0 : -1.0;  // as euler_from_quat
            // A middle bound at or beyond +-90 degrees bounds nothing asin can return.
            b.sin_min = l.min_rad[1] <= -kPi / 2 ? -INFINITY : std::sin(l.min_rad[1]);
            b.sin_max = l.max_rad[1] >= kPi / 2 ? INFINITY : std::sin(l.max_rad[1]);
            for (int a : {0, 2}) {
                const int side = a / 2;
                b.usable[side] = l.max_rad[a] - l.min_rad[a] < kPi - kMargin;
                b.lo[side] = {std::cos(l.min_rad[a]), std::sin(l.min_rad[a])};
                b.hi[side] = {std::cos(l.max_rad[a]), std::sin(l.max_rad[a])};
            }
        }
    }

    bool operator()(int joint, const Quat& local) const {
        const Box& b = boxes_[std::size_t(joint)];
        if (!b.usable[0] || !b.usable[1]) return false;
        const Mat3 r = local.normalized().toRotationMatrix();
        const double s = b.sign * r(b.i, b.k);
        // Beyond this euler_from_quat takes its gimbal-lock branch (1 - 1e-12).
        constexpr double kLockSine = 1 - 1e-9;
        if (!(s > b.sin_min + kMargin && s < b.sin_max - kMargin && std::abs(s) < kLockSine))
            return false;
        return in_sector(b, 0, r(b.k, b.k), -b.sign * r(b.j, b.k)) &&
               in_sector(b, 1, r(b.i, b.i), -b.sign * r(b.i, b.j));
    }

  private:
    // Far above the rounding of the sums here and of asin / atan2 (~1e-16),
    // far below any joint range: a margin of 1e-9 (radians, or in sine).
    static constexpr double kMargin = 1e-9;

    struct Box {
        int i = 0, j = 0, k = 0;
        double sign = 1;
        double sin_min = 0, sin_max = 0;
        bool usable[2] = {false, false};
        Eigen::Vector2d lo[2], hi[2];  // unit directions of the outer bounds
    };

    // atan2(y, x) strictly inside [lo, hi] by the margin: sin(angle - lo) and
    // sin(hi - angle) both above it, which for a sector narrower than pi
    // places the angle between the bounds.
    static bool in_sector(const Box& b, int side, double x, double y) {
        const double len = std::sqrt(x * x + y * y);  // rotation matrix entries: no overflow
        const Eigen::Vector2d& lo = b.lo[side];
        const Eigen::Vector2d& hi = b.hi[side];
        return lo.x() * y - lo.y() * x > kMargin * len && x * hi.y() - y * hi.x() > kMargin * len;
    }

    std::array<Box, kJointCount> boxes_;
};

}  // namespace

const JointLimits& joint_limits(int joint) { return all_limits()[joint]; }

bool clearly_inside_limits(int joint, const Quat& local) {
    static const ClearlyInsideLimits clearly_inside;
    return clearly_inside(joint, local);
}

bool principal_angles_in_box(int joint, const Quat& local, double tolerance_rad) {
    if (clearly_inside_limits(joint, local)) return true;
    const JointLimits& l = joint_limits(joint);
    const EulerAngles a = euler_from_quat(local, l.order);
    return (a.array() >= l.min_rad.array() - tolerance_rad).all() &&
           (a.array() <= l.max_rad.array() + tolerance_rad).all();
}

EulerAngles angles_nearest_range(int joint, const Quat& local) {
    return angles_nearest_range(joint_limits(joint), local);
}

double limit_violation_rad(int joint, const Quat& local) {
    const JointLimits& l = joint_limits(joint);
    return std::max(0.0, violation(l, angles_nearest_range(l, local)));
}

PoseLimitViolation limit_violation(const Pose& pose) {
    PoseLimitViolation worst;
    for (int j = 0; j < kJointCount; ++j)
        if (const double v = limit_violation_rad(j, pose.local[j]); v > worst.angle_rad)
            worst = {v, j};
    return worst;
}

Quat clamp_to_limits(int joint, const Quat& local) {
    const JointLimits& l = joint_limits(joint);
    EulerAngles a = angles_nearest_range(l, local);
    for (int i = 0; i < 3; ++i) a[i] = std::clamp(a[i], l.min_rad[i], l.max_rad[i]);
    return quat_from_euler(a, l.order);
}

Pose clamp_to_limits(const Pose& pose) {
    Pose out = pose;
    for (int j = 0; j < kJointCount; ++j) out.local[j] = clamp_to_limits(j, pose.local[j]);
    return out;
}

}  // namespace reachdb
