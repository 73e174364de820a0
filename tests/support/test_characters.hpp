#pragma once
// Characters built in code for the retarget tests (the Blender-made ones are
// in tests/retarget_cli): a rig from bone world positions, named by a
// convention, with a random rest rotation per bone (other bone axes and
// roll), in a file frame of choice (Z up), with extra bones no joint maps to.
#include <random>
#include <string>
#include <vector>

#include "core/character_rig.hpp"
#include "core/forward_kinematics.hpp"
#include "core/postures.hpp"
#include "core/skeleton.hpp"

namespace reachdb::test {

struct TestBone {
    std::string name, parent;  // parent "" for a top bone
    Vec3 position_ws;          // reachdb axes, metres
};

// The rig of bones given in parent-first order; each bone's rest world
// rotation random (seeded), the whole turned by `file_from_reachdb`.
inline CharacterRig make_test_rig(const std::vector<TestBone>& bones, const Quat& file_from_reachdb,
                                  unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g;
    CharacterRig rig;
    std::vector<RigTransform> world;
    for (const TestBone& b : bones) {
        const int parent = rig.find(b.parent);
        const RigTransform ws{file_from_reachdb * b.position_ws,
                              Quat(g(rng), g(rng), g(rng), g(rng)).normalized()};
        const RigTransform up = parent < 0 ? RigTransform{} : world[std::size_t(parent)];
        rig.names.push_back(b.name);
        rig.parents.push_back(parent);
        rig.rest_translation_m.push_back(up.rotation.conjugate() *
                                         (ws.translation_m - up.translation_m));
        rig.rest_rotation.push_back((up.rotation.conjugate() * ws.rotation).normalized());
        world.push_back(ws);
    }
    return rig;
}

// reachdb's T-pose joints of a body height, with limbs scaled and the arms
// lowered into an A-pose by `arm_drop_rad` (0: T-pose), reachdb axes.
inline std::array<Vec3, kJointCount> humanoid_joints(double height_m, double arm_scale,
                                                     double leg_scale, double arm_drop_rad) {
    Skeleton s = *make_skeleton(height_m);
    for (int j : {kLeftForeArm, kLeftHand, kRightForeArm, kRightHand}) s.offset_ls[j] *= arm_scale;
    for (int j : {kLeftLeg, kLeftFoot, kRightLeg, kRightFoot}) s.offset_ls[j] *= leg_scale;
    const double shorter = (1 - leg_scale) * (s.offset_ls[kLeftLeg].norm() / leg_scale +
                                              s.offset_ls[kLeftFoot].norm() / leg_scale);
    s.offset_ls[kHips].y() -= shorter;
    Pose p = rest_pose(s);
    p.local[kLeftArm] = axis_rotation(2, -arm_drop_rad);
    p.local[kRightArm] = axis_rotation(2, arm_drop_rad);
    const WorldPose w = forward_kinematics(s, p);
    return w.position_ws;
}

// Mixamo names with the "mixamorig:" prefix, fingers below each hand.
inline std::vector<TestBone> mixamo_bones(const std::array<Vec3, kJointCount>& p) {
    std::vector<TestBone> b;
    for (int j = 0; j < kJointCount; ++j)
        b.push_back({"mixamorig:" + std::string(kJointNames[j]),
                     j ? "mixamorig:" + std::string(kJointNames[kJointParents[j]]) : "", p[j]});
    for (const char* side : {"Left", "Right"}) {
        const int hand = std::string(side) == "Left" ? kLeftHand : kRightHand;
        const int fore = std::string(side) == "Left" ? kLeftForeArm : kRightForeArm;
        const Vec3 along = (p[hand] - p[fore]).normalized();
        std::string parent = "mixamorig:" + std::string(side) + "Hand";
        for (int k = 1; k <= 3; ++k) {
            const std::string name =
                "mixamorig:" + std::string(side) + "HandMiddle" + std::to_string(k);
            b.push_back({name, parent, p[hand] + along * (0.09 + 0.03 * k)});
            parent = name;
        }
    }
    return b;
}

// UE5 mannequin names: a root bone on the floor, five spine bones, two neck
// bones, twist bones on the arms and thighs, a finger and an IK prop bone.
inline std::vector<TestBone> ue5_bones(const std::array<Vec3, kJointCount>& p) {
    const auto mid = [](const Vec3& a, const Vec3& b) -> Vec3 { return 0.5 * (a + b); };
    std::vector<TestBone> b = {
        {"root", "", Vec3::Zero()},
        {"pelvis", "root", p[kHips]},
        {"spine_01", "pelvis", p[kSpine]},
        {"spine_02", "spine_01", mid(p[kSpine], p[kSpine1])},
        {"spine_03", "spine_02", p[kSpine1]},
        {"spine_04", "spine_03", mid(p[kSpine1], p[kSpine2])},
        {"spine_05", "spine_04", p[kSpine2]},
        {"neck_01", "spine_05", p[kNeck]},
        {"neck_02", "neck_01", mid(p[kNeck], p[kHead])},
        {"head", "neck_02", p[kHead]},
    };
    for (const char* s : {"l", "r"}) {
        const bool l = std::string(s) == "l";
        const auto n = [&](const char* base) { return std::string(base) + "_" + s; };
        const int sh = l ? kLeftShoulder : kRightShoulder, arm = l ? kLeftArm : kRightArm;
        const int fore = l ? kLeftForeArm : kRightForeArm, hand = l ? kLeftHand : kRightHand;
        b.push_back({n("clavicle"), "spine_05", p[sh]});
        b.push_back({n("upperarm"), n("clavicle"), p[arm]});
        b.push_back({n("upperarm_twist_01"), n("upperarm"), mid(p[arm], p[fore])});
        b.push_back({n("lowerarm"), n("upperarm"), p[fore]});
        b.push_back({n("lowerarm_twist_01"), n("lowerarm"), mid(p[fore], p[hand])});
        b.push_back({n("hand"), n("lowerarm"), p[hand]});
        b.push_back({n("middle_01"), n("hand"), p[hand] + (p[hand] - p[fore]).normalized() * 0.1});
    }
    for (const char* s : {"l", "r"}) {
        const bool l = std::string(s) == "l";
        const auto n = [&](const char* base) { return std::string(base) + "_" + s; };
        const int up = l ? kLeftUpLeg : kRightUpLeg, knee = l ? kLeftLeg : kRightLeg;
        const int foot = l ? kLeftFoot : kRightFoot, toe = l ? kLeftToeBase : kRightToeBase;
        b.push_back({n("thigh"), "pelvis", p[up]});
        b.push_back({n("thigh_twist_01"), n("thigh"), mid(p[up], p[knee])});
        b.push_back({n("calf"), n("thigh"), p[knee]});
        b.push_back({n("foot"), n("calf"), p[foot]});
        b.push_back({n("ball"), n("foot"), p[toe]});
    }
    b.push_back({"ik_hand_root", "root", Vec3::Zero()});
    return b;
}

// Z up, facing -Y (Blender's and Unreal's world): reachdb's +Y to +Z, +Z to -Y.
inline Quat z_up_from_reachdb() { return axis_rotation(0, kPi / 2); }

}  // namespace reachdb::test
