#pragma once
// Random reach parameters as the paper samples them (section 2.3): body
// height 1.50 to 2.00 m in 0.10 m steps, peak hand speed uniform in
// [0.80, 2.00] m/s, goal positions uniform over the reachable workspace,
// hand rotations random within the wrist's range. Motion i depends only on
// (seed, i).
#include <cstdint>
#include <optional>
#include <string_view>

#include "core/body_capsules.hpp"
#include "core/forward_kinematics.hpp"
#include "core/motion.hpp"
#include "core/pose.hpp"

namespace reachdb {

// Which hand reaches: always the right, always the left (the mirror image of
// a right-hand reach, core/mirror.hpp), or each index's own choice, half each.
enum class HandChoice { kRight, kLeft, kBoth };
std::string_view hand_choice_name(HandChoice choice);
std::optional<HandChoice> parse_hand_choice(std::string_view name);  // "right", "left", "both"

struct SamplingOptions {
    double min_height_m = 1.50;
    double max_height_m = 2.00;
    double height_step_m = 0.10;  // heights min, min + step, ... <= max
    double min_velocity_mps = 0.80;
    double max_velocity_mps = 2.00;
    // Workspace, fractions of body height H (world frame of the standing body).
    double min_goal_y_h = 0.285;   // knee height
    double max_goal_y_h = 1.10;    // above the head
    double max_left_x_h = 0.08;    // how far across the midline, to the left (+X)
    double min_front_z_h = -0.05;  // how far behind the shoulders (-Z)
    // Reachable: within arm_extension of the arm's reach of a shoulder that
    // leans up to max_lean_deg about the hip joints toward the goal.
    double arm_extension = 0.95;
    double max_lean_deg = 50;
    double body_gap_m = 0.04;    // goals closer than this to the standing body are skipped
    double min_travel_m = 0.10;  // goals closer than this to the standing palm are skipped
    // Hand rotation: fingers toward the goal, thumb up, then a random twist
    // about the fingers and random wrist flexion and deviation, as fractions
    // of the joint ranges.
    double twist_range_deg = 50;
    double wrist_range_fraction = 0.5;
    double validation_fraction = 0.10;
    HandChoice hands = HandChoice::kRight;

    Status validate() const;
};

// Deterministic: the same (seed, index, options) always give the same
// parameters. Always a right-hand reach (goal to the right); sample_hand
// says whether index i is made as its mirror image.
ReachParams sample_reach(std::uint64_t seed, std::uint64_t index,
                         const SamplingOptions& options = {});

// The goals sample_reach draws from for one body height (world frame of the
// standing body), and the hand rotation its random rotations centre on. A
// goal outside it is one the training data never asked for.
struct ReachWorkspace {
    Skeleton skeleton;
    WorldPose standing_ws;
    BodyCapsules capsules;
    SamplingOptions options;
    Vec3 shoulder_ws, palm_ws, hip_centre_ws;
    double reach_m = 0;           // arm_extension times the arm's length, shoulder to palm
    Vec3 box_min_ws, box_max_ws;  // the box sample_reach draws candidates in

    // Inside the box, within reach of the leaning shoulder, clear of the
    // body and far enough from the standing palm: what sample_reach accepts.
    bool contains(const Vec3& goal_ws) const;
    // Fingers from a relaxed elbow (below the shoulder) toward the goal, thumb as near up as can
    // be, no twist, the wrist at the middle of its flexion and deviation ranges.
    Quat natural_rotation(const Vec3& goal_ws) const;
};

// Fails on a height outside kMinHeightM .. kMaxHeightM or invalid options.
Result<ReachWorkspace> make_reach_workspace(double height_m, const SamplingOptions& options = {});
// The hand of motion i: from its own hash stream for kBoth, so shards,
// merges and resumes see the same choice.
Hand sample_hand(std::uint64_t seed, std::uint64_t index, HandChoice choice);

// Whether motion i belongs to the held-out validation split.
bool is_validation(std::uint64_t seed, std::uint64_t index, double validation_fraction = 0.10);

// 64-bit mix of (seed, index, stream): the per-motion seed of every random choice.
std::uint64_t motion_seed(std::uint64_t seed, std::uint64_t index, std::uint64_t stream);

}  // namespace reachdb
