#pragma once
// The hand terms of the training loss: where the palm ends up and how the
// hand is turned, through forward kinematics of the predicted (raw) pose
// along the chain Hips -> Spine -> Spine1 -> Spine2 -> RightShoulder ->
// RightArm -> RightForeArm -> RightHand, with their exact gradient. The
// pose MSE weighs a hip quaternion error like a finger's; these terms
// weigh what a reach is for (docs/network.md, "Hand loss").
#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "core/motion.hpp"
#include "core/nn/mlp.hpp"
#include "core/skeleton.hpp"

namespace reachdb::nn {

// Joints of the chain from the root to the reaching hand, root first.
inline constexpr int kHandChainLength = 8;
inline constexpr std::array<int, kHandChainLength> kHandChain = {
    kHips, kSpine, kSpine1, kSpine2, kRightShoulder, kRightArm, kRightForeArm, kRightHand};

// A palm error of this many metres, or a hand rotation error of this many
// radians, counts as one unit of the hand terms (an arm of ~1 m turned by
// 0.1 rad moves the palm by 0.1 m, so the two scales weigh alike).
inline constexpr double kHandLossLengthM = 0.1;
inline constexpr double kHandLossAngleRad = 0.1;

// Which part of the chain the hand terms' gradient moves. From the root, the
// cheapest way to put the palm on the goal is to slide the pelvis toward it
// (d palm / d root = I), which the pose MSE then fights and the feet pay
// for (docs/RESULTS.md, "Recipes"); from the spine, the legs and pelvis are
// the pose MSE's alone and the hand terms turn the trunk and the arm.
enum class HandLossFrom : std::uint8_t {
    kRoot,    // the root position and every joint of the chain
    kPelvis,  // the joints of the chain, Hips included; not the root position
    kSpine,   // Spine to RightHand
};
Result<HandLossFrom> parse_hand_loss_from(std::string_view text);
std::string_view hand_loss_from_name(HandLossFrom from);

struct HandLossParams {
    // 0 and 0 is the paper's loss: the pose MSE alone.
    double position_weight = 0;  // per (kHandLossLengthM)^2 of squared palm error
    double rotation_weight = 0;  // per (kHandLossAngleRad)^2 of squared hand angle error
    HandLossFrom from = HandLossFrom::kRoot;
    // The hand terms train the last `networks` networks of the chain (all by
    // default); those before them learn the pose MSE alone, as the paper's.
    int networks = kNetworkCount;
    bool enabled() const { return position_weight > 0 || rotation_weight > 0; }
    // These terms for network `index` of the chain (0-based): off before the last `networks`.
    HandLossParams for_network(int index) const;
    Status validate() const;
};

// What the hand terms of one sample compare against: the skeleton's
// offsets along the chain for the sample's body height and the target
// pose's palm and hand rotation.
struct HandTarget {
    // offsets_ls[k]: joint kHandChain[k + 1] from joint kHandChain[k], in
    // the latter's T-pose frame, metres.
    std::array<Vec3, kHandChainLength - 1> offsets_ls;
    Vec3 palm_ls;   // the palm centre from the RightHand joint, RightHand frame, metres
    Vec3 palm_ws;   // target palm centre, world space, metres
    Quat hand_rot;  // target RightHand world rotation
};

// Fails on a height outside the skeleton's range or a target pose with a
// non-unit quaternion.
Result<HandTarget> make_hand_target(double height_m, std::span<const float> target_pose);

struct HandError {
    Vec3 palm_ws;             // the predicted pose's palm, world space, metres
    double position_m = 0;    // palm to target, metres
    double rotation_rad = 0;  // 2 |q - q_target|, q's sign the nearer: the angle for small ones
    double loss = 0;          // the weighted hand terms
};

// The palm centre of a raw pose (kPoseDims floats, quaternions normalised
// as the chain does) for a body height in range, world space, metres.
Vec3 pose_palm_ws(std::span<const float> pose, double height_m);

// In place, each row of raw network inputs (#rows by kInputDims): the goal
// position made relative to the palm of the row's pose (GoalInput::kFromPalm).
void goal_from_palm(Eigen::Ref<MatrixRM> inputs);

// The hand terms of a raw predicted pose (kPoseDims floats; quaternions need
// not be unit: they are normalised as the chain renormalises them). When
// grad is not empty (kPoseDims), d loss / d pose is added to it for the
// entries params.from lets the hand terms move (the others get none).
HandError hand_error(std::span<const float> pose, const HandTarget& target,
                     const HandLossParams& params, std::span<float> grad = {});

}  // namespace reachdb::nn
