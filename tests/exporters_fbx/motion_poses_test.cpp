#include "exporters/motion_poses.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/postures.hpp"

using namespace reachdb;

TEST_CASE("a motion's frames unpack to poses, bad frames are named", "[exporters][motion]") {
    const Skeleton s = *make_skeleton(1.75);
    Motion motion;
    CHECK_THAT(motion_poses(motion).error().message, Catch::Contains("0 frames"));
    motion.frames = {pack_pose(rest_pose(s)), pack_pose(standing_pose(s))};
    const auto poses = motion_poses(motion);
    REQUIRE(poses.ok());
    REQUIRE(poses->size() == 2);
    CHECK((*poses)[1].local[kRightArm].angularDistance(standing_pose(s).local[kRightArm]) < 1e-6);
    motion.frames[1][5] = NAN;
    const auto bad = motion_poses(motion);
    REQUIRE_FALSE(bad.ok());
    CHECK_THAT(bad.error().message, Catch::StartsWith("motion frame 1: pose vector entry 5"));
}
