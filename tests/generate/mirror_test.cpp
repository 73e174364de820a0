#include "core/mirror.hpp"

#include <catch2/catch.hpp>
#include <random>

#include "core/forward_kinematics.hpp"
#include "core/generate/reach_generator.hpp"
#include "core/generate/reach_sampler.hpp"
#include "core/joint_limits.hpp"
#include "core/postures.hpp"

using namespace reachdb;

namespace {
constexpr double kDoubleTolM = 1e-12;  // the same FK on reflected inputs: rounding only
constexpr double kFloatTolM = 1e-5;    // poses stored as floats
constexpr double kFloatTolRad = 1e-5;
constexpr int kRandomPoses = 200;

// A random pose within every joint's limits, the root moved a little.
Pose random_pose(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Pose p;
    p.root_ws = Vec3(0.2 * unit(rng) - 0.1, 0.9 + 0.1 * unit(rng), 0.2 * unit(rng) - 0.1);
    for (int j = 0; j < kJointCount; ++j) {
        const JointLimits& l = joint_limits(j);
        EulerAngles a;
        for (int k = 0; k < 3; ++k) a[k] = l.min_rad[k] + unit(rng) * (l.max_rad[k] - l.min_rad[k]);
        p.local[j] = quat_from_euler(a, l.order);
    }
    return p;
}

Vec3 left_palm_ws(const Skeleton& s, const WorldPose& w) {
    return to_world(w, kLeftHand, s.end_site_ls[kLeftHand]);
}
}  // namespace

TEST_CASE("mirroring twice gives the pose back", "[core][mirror]") {
    std::mt19937_64 rng(5);
    for (int i = 0; i < kRandomPoses; ++i) {
        const Pose p = random_pose(rng);
        const PoseVector v = pack_pose(p);
        CHECK(mirror_pose(mirror_pose(v)) == v);  // exact: only signs and slots change
        const Pose back = mirror_pose(mirror_pose(p));
        CHECK((back.root_ws - p.root_ws).norm() == 0);
        for (int j = 0; j < kJointCount; ++j) CHECK(back.local[j].coeffs() == p.local[j].coeffs());
    }
}

TEST_CASE("a mirrored pose puts every joint at the reflected place of its partner",
          "[core][mirror]") {
    const Skeleton s = *make_skeleton(1.8);
    std::mt19937_64 rng(6);
    for (int i = 0; i < kRandomPoses; ++i) {
        const Pose p = random_pose(rng);
        const WorldPose w = forward_kinematics(s, p);
        const WorldPose m = forward_kinematics(s, mirror_pose(p));
        for (int j = 0; j < kJointCount; ++j) {
            const int mj = kMirrorJoint[j];
            CHECK((m.position_ws[mj] - mirror_point(w.position_ws[j])).norm() < kDoubleTolM);
            CHECK(rotation_angle_between(m.rotation_ws[mj], mirror_rotation(w.rotation_ws[j])) <
                  1e-9);
        }
        // The reach points: the left palm is the reflected right palm.
        CHECK((left_palm_ws(s, m) - mirror_point(palm_position_ws(s, w))).norm() < kDoubleTolM);
        // The limits are left-right symmetric, so the mirror stays within them.
        CHECK(limit_violation(mirror_pose(p)).angle_rad < 1e-9);
        // And the float vector mirrors the same way.
        const Pose from_vector = *unpack_pose(mirror_pose(pack_pose(p)));
        const WorldPose mv = forward_kinematics(s, from_vector);
        CHECK((mv.position_ws[kLeftHand] - m.position_ws[kLeftHand]).norm() < kFloatTolM);
    }
}

TEST_CASE("the standing pose is its own mirror image", "[core][mirror]") {
    const Skeleton s = *make_skeleton(1.7);
    const Pose p = standing_pose(s);
    const Pose m = mirror_pose(p);
    CHECK((m.root_ws - p.root_ws).norm() < 1e-12);
    for (int j = 0; j < kJointCount; ++j)
        CHECK(rotation_angle_between(m.local[j], p.local[j]) < 1e-9);
}

TEST_CASE("the hands' rest frames map onto each other", "[core][mirror]") {
    // T-pose: both hands identity; the right fingers point along -X, the left along +X.
    const Skeleton s = *make_skeleton(1.75);
    const WorldPose w = forward_kinematics(s, Pose{});
    const Quat right = palm_rotation_ws(w);
    CHECK(rotation_angle_between(mirror_rotation(right), w.rotation_ws[kLeftHand]) < 1e-12);
    // A goal rotation and its mirror turn the fingers to reflected directions.
    const Quat g = Quat(Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()));
    const Vec3 fingers_right = g * Vec3(-1, 0, 0);
    const Vec3 fingers_left = mirror_rotation(g) * Vec3(1, 0, 0);
    CHECK((fingers_left - mirror_point(fingers_right)).norm() < 1e-12);
}

TEST_CASE("a mirrored right-hand reach puts the left palm on the left goal", "[core][mirror]") {
    SamplingOptions so;
    int checked = 0;
    for (std::uint64_t i = 0; i < 12 && checked < 4; ++i) {
        const ReachParams right = sample_reach(3, i, so);
        const auto out = generate_reach(right, {}, i);
        REQUIRE(out.ok());
        if (!out->accepted()) continue;
        ++checked;
        const Motion& r = out->motion();
        const Motion l = mirror_motion(r);
        CHECK(l.hand == Hand::kLeft);
        CHECK(mirror_motion(l).frames == r.frames);
        const ReachParams goal = mirror_params(right);
        CHECK(l.params.goal_ws == goal.goal_ws);
        CHECK(l.params.goal_ws.x() == -right.goal_ws.x());
        const Skeleton s = *make_skeleton(right.height_m);
        const WorldPose wr = forward_kinematics(s, *unpack_pose(r.frames.back()));
        const WorldPose wl = forward_kinematics(s, *unpack_pose(l.frames.back()));
        const double right_error_m = (palm_position_ws(s, wr) - right.goal_ws).norm();
        const double left_error_m = (left_palm_ws(s, wl) - goal.goal_ws).norm();
        CHECK(std::abs(left_error_m - right_error_m) < kFloatTolM);
        CHECK(left_error_m < 0.001);
        const double right_rot = rotation_angle_between(palm_rotation_ws(wr), right.goal_rot);
        const double left_rot = rotation_angle_between(wl.rotation_ws[kLeftHand], goal.goal_rot);
        CHECK(std::abs(left_rot - right_rot) < kFloatTolRad);
        // The motion's metrics are those of the right-hand reach: unchanged.
        CHECK(l.metrics.hand_position_error_m == r.metrics.hand_position_error_m);
    }
    CHECK(checked >= 3);
}
