#include "core/skeleton.hpp"

#include <cmath>

#include "core/text.hpp"

namespace reachdb {

namespace {
// Landmark heights and segment lengths as fractions of body height H, from
// Drillis & Contini (1966) via Winter Fig. 4.1 (see docs/skeleton.md).
constexpr double kHipJointY = 0.530;  // greater trochanter
constexpr double kKneeY = 0.285;
constexpr double kAnkleY = 0.039;
constexpr double kChestY = 0.720;
constexpr double kShoulderY = 0.818;
constexpr double kUpperArm = 0.186;
constexpr double kForearm = 0.146;
constexpr double kHandLength = 0.108;  // wrist to fingertip
constexpr double kFootLength = 0.152;
constexpr double kShoulderWidth = 0.259;  // bi-acromial
// Estimates where the table has no entry (documented in docs/skeleton.md).
constexpr double kPelvisY = 0.545;            // Hips joint, just above the hip joints
constexpr double kHipJointHalfWidth = 0.051;  // hip joint centres, ~0.53 of hip width
constexpr double kNeckBaseY = 0.830;
constexpr double kSkullBaseY = 0.890;
constexpr double kPalmDepth = 0.012;  // palm surface below the hand axis
constexpr double kEyeY = 0.936;       // Drillis & Contini eye height
// Eyes ahead of the skull base: the head capsule's centre (0.010 H ahead,
// body_capsules.cpp) plus most of its 0.055 m radius at 1.75 m, less the
// depth of the eye in the face.
constexpr double kEyeForward = 0.035;
}  // namespace

bool is_leaf(int joint) {
    for (int j = 0; j < kJointCount; ++j)
        if (kJointParents[j] == joint) return false;
    return true;
}

int joint_index(std::string_view name) {
    for (int j = 0; j < kJointCount; ++j)
        if (kJointNames[j] == name) return j;
    return -1;
}

Result<Skeleton> make_skeleton(double height_m) {
    if (!std::isfinite(height_m) || height_m < kMinHeightM || height_m > kMaxHeightM)
        return Error{cat("body height ", height_m, " m is out of range: valid is ", kMinHeightM,
                         " to ", kMaxHeightM, " m")};
    const double h = height_m;
    Skeleton s;
    s.height_m = h;
    auto& o = s.offset_ls;
    o.fill(Vec3::Zero());
    s.end_site_ls.fill(Vec3::Zero());

    o[kHips] = Vec3(0, kPelvisY, 0) * h;
    o[kSpine] = Vec3(0, 0.590 - kPelvisY, 0) * h;
    o[kSpine1] = Vec3(0, 0.650 - 0.590, 0) * h;
    o[kSpine2] = Vec3(0, kChestY - 0.650, 0) * h;
    o[kNeck] = Vec3(0, kNeckBaseY - kChestY, 0) * h;
    o[kHead] = Vec3(0, kSkullBaseY - kNeckBaseY, 0) * h;
    s.end_site_ls[kHead] = Vec3(0, 1.0 - kSkullBaseY, 0) * h;
    s.mid_eye_ls = Vec3(0, kEyeY - kSkullBaseY, kEyeForward) * h;

    // Arms in the T-pose, palms down. Clavicle from the sternum top to the
    // shoulder joint (humeral head just inside the acromion).
    const double shoulder_x = kShoulderWidth / 2 - 0.010;
    const double sternum_y = 0.800;
    const Vec3 clavicle_root(0.020, sternum_y - kChestY, 0);
    const Vec3 clavicle(shoulder_x - 0.020, kShoulderY - 0.008 - sternum_y, 0);
    const Vec3 palm(kPalmFractionOfHand * kHandLength, -kPalmDepth, 0);
    for (double side : {1.0, -1.0}) {  // +1 left (+X), -1 right
        const bool left = side > 0;
        const auto mirror = [&](const Vec3& v) -> Vec3 {
            return Vec3(side * v.x(), v.y(), v.z()) * h;
        };
        o[left ? kLeftShoulder : kRightShoulder] = mirror(clavicle_root);
        o[left ? kLeftArm : kRightArm] = mirror(clavicle);
        o[left ? kLeftForeArm : kRightForeArm] = mirror(Vec3(kUpperArm, 0, 0));
        o[left ? kLeftHand : kRightHand] = mirror(Vec3(kForearm, 0, 0));
        s.end_site_ls[left ? kLeftHand : kRightHand] = mirror(palm);

        o[left ? kLeftUpLeg : kRightUpLeg] =
            mirror(Vec3(kHipJointHalfWidth, kHipJointY - kPelvisY, 0));
        o[left ? kLeftLeg : kRightLeg] = mirror(Vec3(0, kKneeY - kHipJointY, 0));
        o[left ? kLeftFoot : kRightFoot] = mirror(Vec3(0, kAnkleY - kKneeY, 0));
        // Ball of the foot 0.55 foot lengths ahead of the ankle, 0.010 H up.
        o[left ? kLeftToeBase : kRightToeBase] =
            mirror(Vec3(0, 0.010 - kAnkleY, 0.55 * kFootLength));
        s.end_site_ls[left ? kLeftToeBase : kRightToeBase] =
            mirror(Vec3(0, -0.010, 0.20 * kFootLength));
    }
    // Heel 0.25 foot lengths behind the ankle; toe tip; both on the floor.
    s.heel_ls = Vec3(0, -kAnkleY, -0.25 * kFootLength) * h;
    s.toe_tip_ls = Vec3(0, -kAnkleY, 0.75 * kFootLength) * h;
    return s;
}

}  // namespace reachdb
