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
}  // namespace

const JointLimits& joint_limits(int joint) { return all_limits()[joint]; }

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
