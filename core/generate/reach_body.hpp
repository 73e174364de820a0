#pragma once
// The body as the reach generator moves it: 18 active degrees of freedom
// (pelvis translation and rotation, the spine, the right arm) as the
// joint-limit Euler angles of core/joint_limits.hpp, with both legs solved
// by two-bone IK so the feet stay planted where they stand.
#include <array>

#include "core/body_capsules.hpp"
#include "core/forward_kinematics.hpp"
#include "core/pose.hpp"
#include "core/postures.hpp"
#include "core/result.hpp"

namespace reachdb {

inline constexpr int kActiveDofs = 18;
using ActiveConfig = Eigen::Matrix<double, kActiveDofs, 1>;

// Where each group of degrees of freedom starts in an ActiveConfig.
inline constexpr int kDofRoot = 0;       // pelvis translation from standing, world x y z, metres
inline constexpr int kDofHips = 3;       // pelvis rotation: Hips angles (yaw, pitch, roll)
inline constexpr int kDofSpine = 6;      // Spine, Spine1, Spine2 each turn by these angles
inline constexpr int kDofClavicle = 9;   // RightShoulder: protraction, elevation
inline constexpr int kDofShoulder = 11;  // RightArm: 3 angles
inline constexpr int kDofElbow = 14;     // RightForeArm: flexion, pronation
inline constexpr int kDofWrist = 16;     // RightHand: flexion, deviation

// A group of rotation DOFs: the first `count` angles of the joints' Euler
// order (the remaining angle has a zero range). The spine group drives three
// joints with the same angles, sharing the thoracolumbar range as the limits do.
struct DofGroup {
    int first_dof;
    int count;
    std::array<int, 3> joints;
    int joint_count;
};
inline constexpr std::array<DofGroup, 6> kRotationGroups = {{
    {kDofHips, 3, {kHips, -1, -1}, 1},
    {kDofSpine, 3, {kSpine, kSpine1, kSpine2}, 3},
    {kDofClavicle, 2, {kRightShoulder, -1, -1}, 1},
    {kDofShoulder, 3, {kRightArm, -1, -1}, 1},
    {kDofElbow, 2, {kRightForeArm, -1, -1}, 1},
    {kDofWrist, 2, {kRightHand, -1, -1}, 1},
}};

// How far the pelvis may travel from standing, as fractions of body height.
struct PelvisTravel {
    double sideways_h = 0.04;
    double drop_h = 0.12;  // knees bend to lower it
    double back_h = 0.10;  // hips go back to balance a forward lean
    double forward_h = 0.04;

    Status validate() const;
};

struct ReachBody {
    Skeleton skeleton;
    BodyCapsules capsules;
    Pose standing;  // core/postures.hpp standing_pose
    WorldPose standing_world;
    ActiveConfig standing_config;
    ActiveConfig lower, upper;     // hard bounds: joint limits and pelvis travel
    std::array<Vec3, 2> ankle_ws;  // planted ankles (left, right), world space
    std::array<Quat, 2> foot_ws;   // planted foot frames
    double thigh_m = 0, shank_m = 0;
    // Support polygon of the two flat feet: a rectangle on the floor, world x and z.
    double support_min_x = 0, support_max_x = 0, support_min_z = 0, support_max_z = 0;
};

Result<ReachBody> make_reach_body(double height_m, const PelvisTravel& travel = {});

struct BodyState {
    Pose pose;
    WorldPose world;
    bool feet_planted = true;  // false when a leg cannot reach its planted ankle
};

// The full pose for a configuration: active joints set, pelvis lowered where
// a leg would otherwise be over-stretched, legs solved onto the planted feet
// (soft_zone_m: see plant_legs; the default keeps the standing knees soft).
BodyState pose_body(const ReachBody& body, const ActiveConfig& config,
                    double soft_zone_m = kKneeSlackM);

// Sets the planted legs of a pose whose root and Hips rotation are set:
// lowers the pelvis just enough that neither leg is over-stretched, then
// solves each leg onto its planted ankle. Returns whether both reach.
// With soft_zone_m > 0 a leg whose hip is farther than leg length minus
// soft_zone_m from its ankle extends to only leg length - soft_zone_m / 4 -
// zone * exp(-excess / zone), zone = 3/4 soft_zone_m (soft IK): near full
// extension a two-bone knee bends as the square root of the pelvis drop, so
// a millimetre of drop from straight legs moves the knee by centimetres;
// softened, the knee angle is a smooth function of the pelvis height and
// never reaches 0 (at least 3.9 deg at 1.8 m for the default kKneeSlackM).
// The onset is the soft curve's fixed point: legs planted that far below
// full length (the standing pose) stay as they are.
bool plant_legs(const ReachBody& body, Pose& pose, double soft_zone_m = kKneeSlackM);

// The largest range excess of a pose's leg joints (hip, knee, ankle), radians.
double leg_limit_excess_rad(const Pose& pose);

// The largest range excess of a leg joint (hip, knee, ankle) when the legs
// are planted for this configuration, radians; +infinity when a leg cannot reach.
double leg_limit_violation_rad(const ReachBody& body, const ActiveConfig& config,
                               double soft_zone_m = kKneeSlackM);

ActiveConfig clamp_to_bounds(const ReachBody& body, const ActiveConfig& config);

// Signed distance of the centre of mass's floor projection inside the
// support polygon, metres: negative outside.
double support_margin_m(const ReachBody& body, const Vec3& com_ws);

// Heel and toe tip of each foot (left heel, left toe, right heel, right toe), world space.
std::array<Vec3, 4> foot_contacts_ws(const ReachBody& body, const WorldPose& world);

}  // namespace reachdb
