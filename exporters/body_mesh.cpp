#include "exporters/body_mesh.hpp"

#include <cmath>

#include "core/body_capsules.hpp"
#include "core/forward_kinematics.hpp"
#include "core/postures.hpp"

namespace reachdb {

namespace {
constexpr int kSides = 10;    // vertices around the capsule axis
constexpr int kCapRings = 3;  // rings per hemisphere, excluding the pole

// Unit vectors u, v perpendicular to axis (any pair will do: the capsule is round).
void perpendiculars(const Vec3& axis, Vec3& u, Vec3& v) {
    const Vec3 helper = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    u = axis.cross(helper).normalized();
    v = axis.cross(u);
}

void add_capsule(BodyMesh& mesh, const Vec3& a, const Vec3& b, double radius, int joint) {
    const Vec3 ab = b - a;
    const Vec3 axis = ab.norm() > 1e-9 ? Vec3(ab.normalized()) : Vec3(Vec3::UnitY());
    Vec3 u, v;
    perpendiculars(axis, u, v);
    const int base = static_cast<int>(mesh.vertex_ws.size());
    auto add = [&](const Vec3& p) {
        mesh.vertex_ws.push_back(p);
        mesh.vertex_joint.push_back(joint);
    };
    // Rings from the a pole to the b pole: the a hemisphere, then the b one.
    add(a - radius * axis);
    int rings = 0;
    for (int end = 0; end < 2; ++end) {
        for (int k = 0; k < kCapRings; ++k) {
            // Polar angle from the axis: (k+1)/kCapRings of a quarter turn.
            const double t = (end == 0 ? k + 1 : kCapRings - k) * (kPi / 2) / kCapRings;
            const double along = (end == 0 ? -1 : 1) * radius * std::cos(t);
            const double across = radius * std::sin(t);
            const Vec3 centre = (end == 0 ? a : b) + along * axis;
            for (int s = 0; s < kSides; ++s) {
                const double phi = 2 * kPi * s / kSides;
                add(centre + across * (std::cos(phi) * u + std::sin(phi) * v));
            }
            ++rings;
        }
    }
    add(b + radius * axis);
    const int pole_a = base, pole_b = base + 1 + rings * kSides;
    auto ring = [&](int r, int s) { return base + 1 + r * kSides + (s % kSides); };
    // Faces wind counter-clockwise seen from outside (u x v = axis).
    for (int s = 0; s < kSides; ++s) mesh.faces.push_back({pole_a, ring(0, s + 1), ring(0, s)});
    for (int r = 0; r + 1 < rings; ++r)
        for (int s = 0; s < kSides; ++s)
            mesh.faces.push_back({ring(r, s), ring(r, s + 1), ring(r + 1, s + 1), ring(r + 1, s)});
    for (int s = 0; s < kSides; ++s)
        mesh.faces.push_back({ring(rings - 1, s), ring(rings - 1, s + 1), pole_b});
}
}  // namespace

BodyMesh make_body_mesh(const Skeleton& skeleton) {
    const WorldPose rest = forward_kinematics(skeleton, rest_pose(skeleton));
    BodyMesh mesh;
    for (const Capsule& c : make_body_capsules(skeleton).capsules)
        add_capsule(mesh, to_world(rest, c.joint, c.a_ls), to_world(rest, c.joint, c.b_ls),
                    c.radius_m, c.joint);
    return mesh;
}

BodyPart body_part(int joint, Hand reaching_hand) {
    const bool right_arm = joint >= kRightShoulder && joint <= kRightHand;
    const bool left_arm = joint >= kLeftShoulder && joint <= kLeftHand;
    if (reaching_hand == Hand::kRight ? right_arm : left_arm) return BodyPart::kReachingArm;
    if (left_arm || (joint >= kLeftUpLeg && joint <= kLeftToeBase)) return BodyPart::kLeftSide;
    return BodyPart::kBody;
}

Rgb body_part_rgb(BodyPart part) {
    switch (part) {
        case BodyPart::kReachingArm:
            return {0.85, 0.45, 0.10};
        case BodyPart::kLeftSide:
            return {0.35, 0.45, 0.60};
        case BodyPart::kBody:
            break;
    }
    return {0.45, 0.60, 0.80};
}

}  // namespace reachdb
