#include "core/nn/hand_loss.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/forward_kinematics.hpp"
#include "core/pose.hpp"

using namespace reachdb;
using namespace reachdb::nn;

namespace {
// A pose with every joint turned at random (up to ~1 rad per axis), the
// root moved; quaternions scaled off unit length by up to 20 % when `stretch`.
PoseVector random_pose(std::mt19937& rng, bool stretch) {
    std::uniform_real_distribution<double> u(-1, 1);
    Pose pose;
    pose.root_ws = Vec3(0.1 * u(rng), 0.9 + 0.1 * u(rng), 0.1 * u(rng));
    for (Quat& q : pose.local) q = Quat(1, 0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)).normalized();
    PoseVector v = pack_pose(pose);
    if (stretch)
        for (int j = 0; j < kJointCount; ++j) {
            const float s = float(1 + 0.2 * u(rng));
            for (int i = 0; i < 4; ++i) v[std::size_t(joint_quat_index(j) + i)] *= s;
        }
    return v;
}

PoseVector unit_quaternions(PoseVector v) {
    for (int j = 0; j < kJointCount; ++j) {
        float n = 0;
        for (int i = 0; i < 4; ++i)
            n += v[std::size_t(joint_quat_index(j) + i)] * v[std::size_t(joint_quat_index(j) + i)];
        for (int i = 0; i < 4; ++i) v[std::size_t(joint_quat_index(j) + i)] /= std::sqrt(n);
    }
    return v;
}
}  // namespace

TEST_CASE("the hand terms measure the palm and hand rotation by forward kinematics",
          "[nn][hand_loss]") {
    std::mt19937 rng(15);
    const double height_m = 1.83;
    const Skeleton skeleton = *make_skeleton(height_m);
    const HandLossParams weights{1, 1};
    for (int trial = 0; trial < 20; ++trial) {
        const PoseVector target = random_pose(rng, false), pose = random_pose(rng, true);
        const HandTarget t = *make_hand_target(height_m, target);
        CHECK(hand_error(target, t, weights).loss < 1e-10);  // its own target: no error

        const HandError e = hand_error(pose, t, weights);
        const WorldPose world = forward_kinematics(skeleton, *unpack_pose(unit_quaternions(pose)));
        const Vec3 palm = palm_position_ws(skeleton, world);
        // float inputs: the palm agrees to float rounding of the pose (~1e-7 m).
        constexpr double kFloatRoundingM = 1e-6;
        CHECK((e.palm_ws - palm).norm() < kFloatRoundingM);
        CHECK(std::abs(e.position_m - (palm - t.palm_ws).norm()) < kFloatRoundingM);
        const double angle_rad = palm_rotation_ws(world).angularDistance(t.hand_rot);
        // 2 |q - q*| = 4 sin(angle / 4): the angle to 1 % below 1 rad.
        CHECK(std::abs(e.rotation_rad - 4 * std::sin(angle_rad / 4)) < 1e-5);
        const double expected_loss = std::pow(e.position_m / kHandLossLengthM, 2) +
                                     std::pow(e.rotation_rad / kHandLossAngleRad, 2);
        CHECK(e.loss == Approx(expected_loss).epsilon(1e-9));
    }
}

// d loss / d pose for every entry by central differences.
std::array<double, kPoseDims> numeric_gradient(const PoseVector& pose, const HandTarget& t,
                                               const HandLossParams& weights) {
    // A step of 1e-3 on pose entries of order 1: truncation ~1e-6 of the
    // gradient, the float step's rounding ~1e-4 relative at worst.
    constexpr float kStep = 1e-3f;
    std::array<double, kPoseDims> g{};
    for (int i = 0; i < kPoseDims; ++i) {
        PoseVector plus = pose, minus = pose;
        plus[std::size_t(i)] += kStep;
        minus[std::size_t(i)] -= kStep;
        const double step = double(plus[std::size_t(i)]) - double(minus[std::size_t(i)]);
        g[std::size_t(i)] =
            (hand_error(plus, t, weights).loss - hand_error(minus, t, weights).loss) / step;
    }
    return g;
}

TEST_CASE("the hand loss gradient equals central finite differences", "[nn][hand_loss]") {
    std::mt19937 rng(16);
    const HandLossParams weights{0.7, 1.3};
    for (int trial = 0; trial < 20; ++trial) {
        const double height_m = 1.5 + 0.03 * trial;
        const HandTarget t = *make_hand_target(height_m, random_pose(rng, false));
        PoseVector pose = random_pose(rng, true);
        std::array<float, kPoseDims> grad{};
        hand_error(pose, t, weights, grad);
        double largest = 0;
        for (float g : grad) largest = std::max(largest, double(std::abs(g)));
        REQUIRE(largest > 1);  // the errors are not near zero: the test tests something
        const auto numeric = numeric_gradient(pose, t, weights);
        for (int i = 0; i < kPoseDims; ++i) {
            INFO("trial " << trial << " entry " << i);
            CHECK(std::abs(numeric[std::size_t(i)] - grad[std::size_t(i)]) < 1e-3 * largest);
        }
        // Joints off the chain do not move the hand.
        for (int j : {kHead, kLeftArm, kRightUpLeg, kLeftToeBase})
            for (int c = 0; c < 4; ++c) CHECK(grad[std::size_t(joint_quat_index(j) + c)] == 0);
    }
}

TEST_CASE("the hand loss moves only what its 'from' allows", "[nn][hand_loss]") {
    std::mt19937 rng(17);
    const HandTarget t = *make_hand_target(1.75, random_pose(rng, false));
    const PoseVector pose = random_pose(rng, true);
    std::array<float, kPoseDims> all{};
    hand_error(pose, t, {0.7, 1.3, HandLossFrom::kRoot}, all);
    for (HandLossFrom from : {HandLossFrom::kPelvis, HandLossFrom::kSpine}) {
        INFO(hand_loss_from_name(from));
        const HandLossParams weights{0.7, 1.3, from};
        std::array<float, kPoseDims> grad{};
        const HandError e = hand_error(pose, t, weights, grad);
        CHECK(e.loss == hand_error(pose, t, {0.7, 1.3}).loss);  // the loss is the same
        const int hips = joint_quat_index(kHips);
        for (int i = 0; i < kPoseDims; ++i) {
            const bool root = i >= kPoseRootIndex && i < kPoseRootIndex + 3;
            const bool pelvis = i >= hips && i < hips + 4;
            const bool frozen = root || (pelvis && from == HandLossFrom::kSpine);
            INFO("entry " << i);
            if (frozen) {
                CHECK(all[std::size_t(i)] != 0);  // it would have moved
                CHECK(grad[std::size_t(i)] == 0);
            } else {
                CHECK(grad[std::size_t(i)] == all[std::size_t(i)]);
            }
        }
    }
    CHECK(*parse_hand_loss_from("spine") == HandLossFrom::kSpine);
    CHECK(parse_hand_loss_from("legs").error().message ==
          "hand loss from 'legs': valid is root, pelvis or spine");
}

TEST_CASE("hand loss weights are checked", "[nn][hand_loss]") {
    CHECK(HandLossParams{0, 0}.validate().ok());
    CHECK_FALSE(HandLossParams{0, 0}.enabled());
    CHECK(HandLossParams{0, 2}.enabled());
    CHECK(HandLossParams{-1, 0}.validate().error().message ==
          "hand position weight -1: valid is >= 0");
    CHECK_FALSE(HandLossParams{0, NAN}.validate().ok());
    CHECK_FALSE(make_hand_target(3.0, PoseVector{}).ok());  // a 3 m body
}
