// Joint mapping by name and retargeting onto characters built in code
// (docs/retarget.md): the proxy skeleton's proportions, and every mapped
// bone and the reach point on the character where the proxy has them, for
// A- and T-posed rigs with other bone axes, extra bones and Z up.
#include "core/retarget.hpp"

#include <catch2/catch.hpp>
#include <random>

#include "core/forward_kinematics.hpp"
#include "core/joint_mapping.hpp"
#include "tests/support/test_characters.hpp"

using namespace reachdb;
using namespace reachdb::test;

namespace {
// Bone positions composed in double precision through a few dozen bones.
constexpr double kSameM = 1e-9;

std::vector<RigTransform> compose(const CharacterRig& rig, const std::vector<RigTransform>& local) {
    std::vector<RigTransform> world(local.size());
    for (std::size_t b = 0; b < local.size(); ++b) {
        const int p = rig.parents[b];
        const RigTransform up = p < 0 ? RigTransform{} : world[std::size_t(p)];
        world[b] = {up.translation_m + up.rotation * local[b].translation_m,
                    up.rotation * local[b].rotation};
    }
    return world;
}

Pose random_pose(std::mt19937& rng, const Pose& base) {
    std::uniform_real_distribution<double> u(-0.6, 0.6);
    Pose p = base;
    for (int j = 0; j < kJointCount; ++j)
        p.local[j] = (p.local[j] * axis_rotation(0, u(rng)) * axis_rotation(1, u(rng)) *
                      axis_rotation(2, u(rng)))
                         .normalized();
    p.root_ws += Vec3(u(rng), u(rng), u(rng)) * 0.1;
    return p;
}

CharacterRig without(const CharacterRig& rig, const std::string& name, const std::string& rename) {
    CharacterRig r = rig;
    r.names[std::size_t(r.find(name))] = rename;
    return r;
}
}  // namespace

TEST_CASE("joints map by name for each convention", "[core][retarget]") {
    const auto joints = humanoid_joints(1.75, 1.0, 1.0, 0.0);
    const CharacterRig mixamo = make_test_rig(mixamo_bones(joints), Quat::Identity(), 1);
    auto m = map_joints(mixamo);
    REQUIRE(m);
    CHECK(m->convention == "Mixamo");
    for (int j = 0; j < kJointCount; ++j)
        CHECK(mixamo.names[std::size_t(m->bone[j])] == "mixamorig:" + std::string(kJointNames[j]));

    const CharacterRig ue5 = make_test_rig(ue5_bones(joints), z_up_from_reachdb(), 2);
    auto u = map_joints(ue5);
    REQUIRE(u);
    CHECK(u->convention == "Unreal UE5 mannequin");
    CHECK(ue5.names[std::size_t(u->bone[kSpine1])] == "spine_03");
    CHECK(ue5.names[std::size_t(u->bone[kRightToeBase])] == "ball_r");
    CHECK(mapping_table(ue5, *u).find("RightForeArm   ->  lowerarm_r") != std::string::npos);
}

TEST_CASE("a rig missing an arm bone is refused, and a mapping fixes it", "[core][retarget]") {
    const auto joints = humanoid_joints(1.75, 1.0, 1.0, 0.0);
    const CharacterRig rig =
        without(make_test_rig(ue5_bones(joints), Quat::Identity(), 3), "lowerarm_r", "elbow_r");
    auto m = map_joints(rig);
    REQUIRE_FALSE(m);
    CHECK(m.error().kind == ErrorKind::kInvalidInput);
    CHECK_THAT(m.error().message, Catch::Contains("no bone for RightForeArm") &&
                                      Catch::Contains("lowerarm_r") &&
                                      Catch::Contains("--mapping"));
    const MappingOverride fix[] = {{kRightForeArm, "elbow_r"}};
    auto fixed = map_joints(rig, fix);
    REQUIRE(fixed);
    CHECK(rig.names[std::size_t(fixed->bone[kRightForeArm])] == "elbow_r");

    const MappingOverride wrong[] = {{kRightForeArm, "no_such_bone"}};
    CHECK_THAT(map_joints(rig, wrong).error().message, Catch::Contains("'no_such_bone'"));
    // A bone that does not hang below its parent joint's bone.
    const MappingOverride crossed[] = {{kRightForeArm, "upperarm_twist_01_l"}};
    CHECK_THAT(map_joints(rig, crossed).error().message, Catch::Contains("does not hang below"));
}

TEST_CASE("the proxy has the character's proportions in reachdb's T-pose", "[core][retarget]") {
    // An A-posed UE5 rig, Z up, 1.62 m, forearms 15 % and shanks 10 % longer.
    const auto joints = humanoid_joints(1.62, 1.15, 1.1, deg_to_rad(45));
    const CharacterRig rig = make_test_rig(ue5_bones(joints), z_up_from_reachdb(), 4);
    auto proxy = make_character_proxy(rig, *map_joints(rig));
    REQUIRE(proxy);
    const Skeleton& s = proxy->skeleton;
    // The humanoid_joints body of 1.62 m stands on longer shanks: its head is higher.
    const double longer_m = joints[kHead].y() - humanoid_joints(1.62, 1, 1, 0)[kHead].y();
    CHECK(s.height_m == Approx(1.62 * (1 + longer_m / humanoid_joints(1.62, 1, 1, 0)[kHead].y())));
    // Arms straight out along -X for the right side, whatever the A-pose.
    CHECK(s.offset_ls[kRightHand].normalized().x() == Approx(-1).margin(1e-9));
    CHECK(s.offset_ls[kRightHand].norm() ==
          Approx((joints[kRightHand] - joints[kRightForeArm]).norm()));
    CHECK(s.offset_ls[kLeftFoot].norm() == Approx((joints[kLeftFoot] - joints[kLeftLeg]).norm()));
    // The A-pose is not the T-pose: the alignment of the upper arm turns it 45 degrees.
    CHECK(rad_to_deg(proxy->alignment[kRightArm].angularDistance(Quat::Identity())) ==
          Approx(45).margin(0.5));
}

TEST_CASE("every mapped bone and the reach point sit where the proxy's joints are",
          "[core][retarget]") {
    struct Case {
        const char* name;
        CharacterRig rig;
        ReachPoint point;
    };
    const std::vector<Case> cases = {
        {"mixamo T-pose",
         make_test_rig(mixamo_bones(humanoid_joints(1.8, 1, 1, 0)), Quat::Identity(), 5),
         ReachPoint::kPalm},
        {"ue5 A-pose, Z up",
         make_test_rig(ue5_bones(humanoid_joints(1.65, 1.1, 0.95, 0.7)), z_up_from_reachdb(), 6),
         ReachPoint::kHandEnd},
    };
    std::mt19937 rng(7);
    for (const Case& c : cases) {
        INFO(c.name);
        auto proxy = make_character_proxy(c.rig, *map_joints(c.rig), c.point);
        REQUIRE(proxy);
        const int hand_bone = proxy->mapping.bone[kRightHand];
        Vec3 palm_in_hand = Vec3::Zero();
        for (int trial = 0; trial < 20; ++trial) {
            const Pose pose = random_pose(rng, standing_pose(proxy->skeleton));
            const WorldPose w = forward_kinematics(proxy->skeleton, pose);
            const auto world = compose(proxy->rig, character_pose(*proxy, pose));
            for (int j = 0; j < kJointCount; ++j) {
                if (proxy->mapping.bone[j] < 0) continue;
                INFO(kJointNames[j]);
                CHECK((world[std::size_t(proxy->mapping.bone[j])].translation_m - w.position_ws[j])
                          .norm() < kSameM);
            }
            // The reach point is fixed in the character's hand bone.
            const RigTransform& h = world[std::size_t(hand_bone)];
            const Vec3 local =
                h.rotation.conjugate() * (palm_position_ws(proxy->skeleton, w) - h.translation_m);
            if (trial > 0) CHECK((local - palm_in_hand).norm() < kSameM);
            palm_in_hand = local;
        }
    }
}

TEST_CASE("bones without a joint keep their rest pose relative to their parent",
          "[core][retarget]") {
    const CharacterRig rig =
        make_test_rig(ue5_bones(humanoid_joints(1.7, 1, 1, 0.5)), z_up_from_reachdb(), 8);
    auto proxy = make_character_proxy(rig, *map_joints(rig));
    REQUIRE(proxy);
    std::mt19937 rng(9);
    const auto local = character_pose(*proxy, random_pose(rng, standing_pose(proxy->skeleton)));
    for (const char* name : {"upperarm_twist_01_r", "middle_01_l", "spine_04", "ik_hand_root"}) {
        const auto b = std::size_t(proxy->rig.find(name));
        CHECK(local[b].rotation.angularDistance(proxy->rig.rest_rotation[b]) < 1e-9);
        CHECK((local[b].translation_m - proxy->rig.rest_translation_m[b]).norm() < kSameM);
    }
}
