// Ground-truth reaches re-solved on characters of other proportions
// (core/nn/character_resolve.hpp): the reach point on the goal at the last
// frame, the feet planted and the joints in range, measured on the character,
// for either hand.
#include "core/nn/character_resolve.hpp"

#include <catch2/catch.hpp>

#include "core/forward_kinematics.hpp"
#include "core/generate/reach_generator.hpp"
#include "core/generate/reach_sampler.hpp"
#include "core/mirror.hpp"
#include "core/retarget.hpp"
#include "tests/support/test_characters.hpp"

using namespace reachdb;
using namespace reachdb::test;

namespace {
// The promise: the hand within 1 mm of the goal at the end.
constexpr double kOnGoalM = 0.001;
// Feet planted by two-bone IK onto the standing ankles: float rounding.
constexpr double kPlantedM = 1e-4;
// reachdb eval counts a joint beyond its range by more than 0.1 degree.
constexpr double kLimitRad = deg_to_rad(0.1);
}  // namespace

TEST_CASE("reaches re-solved on a character end on the goal with planted feet", "[nn][retarget]") {
    // A shorter UE5 mannequin in A-pose with longer forearms and shanks.
    const CharacterRig rig = make_test_rig(
        ue5_bones(humanoid_joints(1.62, 1.15, 1.1, deg_to_rad(40))), z_up_from_reachdb(), 11);
    const auto proxy = make_character_proxy(rig, *map_joints(rig));
    REQUIRE(proxy);
    int motions = 0;
    for (std::uint64_t i = 0; motions < 4; ++i) {
        ReachParams p = sample_reach(21, i);
        p.height_m = proxy->skeleton.height_m;
        const auto gt = generate_reach(p, GenerateOptions{}, i);
        if (!gt.ok() || !gt->accepted()) continue;
        // Two of them as left-hand reaches, as generate_batch makes them.
        Motion m = motions % 2 ? mirror_motion(gt->motion()) : gt->motion();
        ++motions;
        INFO("motion " << i << ", hand " << hand_name(m.hand));
        auto on = nn::resolve_on_character(m, proxy->skeleton);
        REQUIRE(on);
        CHECK(on->metrics.hand_position_error_m < kOnGoalM);
        CHECK(on->metrics.max_foot_slide_m < kPlantedM);
        CHECK(on->metrics.limit_violation_rad < kLimitRad);
        CHECK(on->frames.size() == m.frames.size());
        // The same body seen on the character's bones: the reaching hand's
        // reach point, from the right-hand proxy or its mirror image.
        const Skeleton& s = proxy->skeleton;
        const Pose end = *unpack_pose(on->frames.back());
        const WorldPose w = forward_kinematics(s, end);
        const int hand = m.hand == Hand::kLeft ? kLeftHand : kRightHand;
        CHECK((to_world(w, hand, s.end_site_ls[hand]) - m.params.goal_ws).norm() < kOnGoalM);
    }
}
