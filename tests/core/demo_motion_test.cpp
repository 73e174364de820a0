#include "core/demo_motion.hpp"

#include <catch2/catch.hpp>

#include "core/forward_kinematics.hpp"
#include "core/joint_limits.hpp"
#include "core/postures.hpp"

using namespace reachdb;

namespace {
// Slerp between two in-range rotations may leave a multi-axis range by a
// hair; a tenth of a degree is far below what a viewer could see.
constexpr double kLimitSlackRad = deg_to_rad(0.1);
}  // namespace

TEST_CASE("demo motion reaches forward and back within joint limits", "[core][demo]") {
    const Skeleton s = *make_skeleton(1.80);
    const std::vector<Pose> frames = demo_motion(s, 30.0);
    CHECK(frames.size() == 46);  // 1.5 s at 30 fps, both ends included
    const WorldPose start = forward_kinematics(s, standing_pose(s));
    const WorldPose first = forward_kinematics(s, frames.front());
    const WorldPose last = forward_kinematics(s, frames.back());
    for (int j = 0; j < kJointCount; ++j) {
        CHECK((first.position_ws[j] - start.position_ws[j]).norm() < 1e-12);
        CHECK((last.position_ws[j] - start.position_ws[j]).norm() < 1e-12);
    }
    double farthest_z = -1;
    for (const Pose& p : frames) {
        CHECK(limit_violation(p).angle_rad < kLimitSlackRad);
        farthest_z = std::max(farthest_z, palm_position_ws(s, forward_kinematics(s, p)).z());
    }
    // At the middle the palm is well in front of the body, about shoulder height.
    const WorldPose mid = forward_kinematics(s, demo_reach_pose(s));
    const Vec3 palm = palm_position_ws(s, mid);
    CHECK(palm.z() > 0.45);
    CHECK(std::abs(palm.y() - mid.position_ws[kRightArm].y()) < 0.15);
    // The frames pass near the reach pose (45 intervals: no frame sits exactly at the middle).
    CHECK(farthest_z == Approx(palm.z()).margin(0.01));
}
