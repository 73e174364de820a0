#include "core/generate/reach_sampler.hpp"

#include <cmath>
#include <random>

#include "core/body_capsules.hpp"
#include "core/forward_kinematics.hpp"
#include "core/joint_limits.hpp"
#include "core/postures.hpp"
#include "core/text.hpp"

namespace reachdb {

namespace {
// SplitMix64 finaliser (Steele, Lea & Flood 2014).
std::uint64_t mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}
constexpr std::uint64_t kParamsStream = 1, kValidationStream = 2;
constexpr std::uint64_t kHandStream = 4;  // 3 is the planner's (batch.cpp)
constexpr double kTwoTo64 = 18446744073709551616.0;

// Neutral hand frame for a reach direction: fingers (-X of the hand) along
// it, thumb (+Z) as near up as can be, palm (-Y) facing the body's midline.
Quat neutral_hand(const Vec3& direction) {
    const Vec3 d = direction.normalized();
    constexpr double kNearVertical = 0.95;  // |cos| beyond which "up" gives no thumb direction
    const Vec3 ref = std::abs(d.y()) < kNearVertical
                         ? Vec3(Vec3::UnitY())
                         : Vec3(Vec3::UnitZ() * (d.y() > 0 ? -1.0 : 1.0));
    const Vec3 thumb = (ref - ref.dot(d) * d).normalized();
    const Vec3 palm = thumb.cross(d);
    Mat3 m;
    m.col(0) = -d;
    m.col(1) = -palm;
    m.col(2) = thumb;
    return Quat(m).normalized();
}
}  // namespace

std::uint64_t motion_seed(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
    return mix(mix(mix(seed) ^ index) ^ (stream * 0xd1b54a32d192ed03ull));
}

Status SamplingOptions::validate() const {
    if (!std::isfinite(min_height_m) || !std::isfinite(max_height_m) ||
        min_height_m < kMinHeightM || max_height_m > kMaxHeightM || min_height_m > max_height_m)
        return Error{cat("height range ", min_height_m, " to ", max_height_m,
                         " m is invalid: valid is within ", kMinHeightM, " to ", kMaxHeightM,
                         " m, min <= max")};
    if (!std::isfinite(height_step_m) || height_step_m < 0)
        return Error{cat("height step ", height_step_m, " m must be >= 0 (0: continuous)")};
    if (!std::isfinite(min_velocity_mps) || !std::isfinite(max_velocity_mps) ||
        min_velocity_mps < kMinSpeedMps || max_velocity_mps > kMaxSpeedMps ||
        min_velocity_mps > max_velocity_mps)
        return Error{cat("velocity range ", min_velocity_mps, " to ", max_velocity_mps,
                         " m/s is invalid: valid is within ", kMinSpeedMps, " to ", kMaxSpeedMps,
                         " m/s, min <= max")};
    if (!std::isfinite(min_goal_y_h) || !std::isfinite(max_goal_y_h) || min_goal_y_h < 0 ||
        max_goal_y_h > 1.5 || min_goal_y_h >= max_goal_y_h)
        return Error{cat("goal height range ", min_goal_y_h, " to ", max_goal_y_h,
                         " (fractions of body height) is invalid: valid is 0 <= min < max <= 1.5")};
    for (double v : {max_left_x_h, min_front_z_h})
        if (!std::isfinite(v) || std::abs(v) > 0.5)
            return Error{cat("workspace bound ", v,
                             " (fraction of body height) is out of range: valid is -0.5 to 0.5")};
    if (!std::isfinite(arm_extension) || arm_extension <= 0 || arm_extension > 1.2)
        return Error{cat("arm extension ", arm_extension, " is out of range: valid is (0, 1.2]")};
    if (!std::isfinite(max_lean_deg) || max_lean_deg < 0 || max_lean_deg > 90)
        return Error{cat("max lean ", max_lean_deg, " deg is out of range: valid is 0 to 90")};
    if (!std::isfinite(body_gap_m) || body_gap_m < 0 || body_gap_m > 0.5)
        return Error{cat("body gap ", body_gap_m, " m is out of range: valid is 0 to 0.5")};
    if (!std::isfinite(min_travel_m) || min_travel_m < 0 || min_travel_m > 1)
        return Error{cat("min travel ", min_travel_m, " m is out of range: valid is 0 to 1")};
    if (!std::isfinite(twist_range_deg) || twist_range_deg < 0 || twist_range_deg > 180)
        return Error{
            cat("twist range ", twist_range_deg, " deg is out of range: valid is 0 to 180")};
    if (!std::isfinite(wrist_range_fraction) || wrist_range_fraction < 0 ||
        wrist_range_fraction > 1)
        return Error{cat("wrist range fraction ", wrist_range_fraction,
                         " is out of range: valid is 0 to 1")};
    if (!std::isfinite(validation_fraction) || validation_fraction < 0 || validation_fraction > 1)
        return Error{
            cat("validation fraction ", validation_fraction, " is out of range: valid is 0 to 1")};
    return {};
}

std::string_view hand_choice_name(HandChoice c) {
    switch (c) {
        case HandChoice::kRight:
            return "right";
        case HandChoice::kLeft:
            return "left";
        case HandChoice::kBoth:
            return "both";
    }
    return "";
}

std::optional<HandChoice> parse_hand_choice(std::string_view name) {
    for (HandChoice c : {HandChoice::kRight, HandChoice::kLeft, HandChoice::kBoth})
        if (name == hand_choice_name(c)) return c;
    return std::nullopt;
}

Hand sample_hand(std::uint64_t seed, std::uint64_t index, HandChoice choice) {
    switch (choice) {
        case HandChoice::kRight:
            return Hand::kRight;
        case HandChoice::kLeft:
            return Hand::kLeft;
        case HandChoice::kBoth:
            return static_cast<double>(motion_seed(seed, index, kHandStream)) / kTwoTo64 < 0.5
                       ? Hand::kLeft
                       : Hand::kRight;
    }
    return Hand::kRight;
}

bool is_validation(std::uint64_t seed, std::uint64_t index, double fraction) {
    return static_cast<double>(motion_seed(seed, index, kValidationStream)) / kTwoTo64 < fraction;
}

namespace {
// sample_reach's options are checked by its callers (once, not per motion).
ReachWorkspace workspace_of(Skeleton skeleton, const SamplingOptions& o) {
    ReachWorkspace ws;
    ws.skeleton = std::move(skeleton);
    ws.options = o;
    const Skeleton& sk = ws.skeleton;
    const double h = sk.height_m;
    ws.standing_ws = forward_kinematics(sk, standing_pose(sk));
    ws.capsules = make_body_capsules(sk);
    const WorldPose& w = ws.standing_ws;
    ws.shoulder_ws = w.position_ws[kRightArm];
    ws.palm_ws = palm_position_ws(sk, w);
    ws.hip_centre_ws = 0.5 * (w.position_ws[kLeftUpLeg] + w.position_ws[kRightUpLeg]);
    ws.reach_m =
        o.arm_extension * (sk.offset_ls[kRightForeArm].norm() + sk.offset_ls[kRightHand].norm() +
                           sk.end_site_ls[kRightHand].norm());
    const double max_lateral = ws.shoulder_ws.x() - ws.reach_m - 0.5 * h;  // right is -X
    ws.box_min_ws = Vec3(max_lateral, o.min_goal_y_h * h, o.min_front_z_h * h);
    ws.box_max_ws =
        Vec3(o.max_left_x_h * h, o.max_goal_y_h * h, ws.shoulder_ws.z() + ws.reach_m + 0.5 * h);
    return ws;
}
}  // namespace

namespace {
Vec3 natural_elbow_ws(const ReachWorkspace& ws) {
    // The fingers continue the forearm, and a relaxed elbow hangs below the
    // shoulder: point them from there, so near goals do not need the wrist
    // bent to its end (Soechting & Flanders 1989: the elbow stays low).
    constexpr double kElbowDrop = 0.6;  // of the upper arm's length
    return ws.shoulder_ws - Vec3(0, kElbowDrop * ws.skeleton.offset_ls[kRightForeArm].norm(), 0);
}
}  // namespace

Result<ReachWorkspace> make_reach_workspace(double height_m, const SamplingOptions& o) {
    REACHDB_TRY(o.validate());
    auto s = make_skeleton(height_m);
    REACHDB_TRY(s);
    return workspace_of(std::move(*s), o);
}

bool ReachWorkspace::contains(const Vec3& g) const {
    if ((g.array() < box_min_ws.array()).any() || (g.array() > box_max_ws.array()).any())
        return false;
    if ((g - palm_ws).norm() < options.min_travel_m) return false;
    // The shoulder swung about the hips toward the goal's horizontal direction.
    Vec3 toward = g - hip_centre_ws;
    toward.y() = 0;
    const Vec3 axis =
        toward.norm() > 1e-6 ? Vec3(Vec3::UnitY().cross(toward).normalized()) : Vec3::UnitX();
    constexpr int kLeanSteps = 6;
    bool reachable = false;
    for (int k = 0; k <= kLeanSteps && !reachable; ++k) {
        const double lean = deg_to_rad(options.max_lean_deg) * k / kLeanSteps;
        const Vec3 sh =
            hip_centre_ws + Eigen::AngleAxisd(lean, axis) * (shoulder_ws - hip_centre_ws);
        reachable = (g - sh).norm() <= reach_m;
    }
    if (!reachable) return false;
    for (const Capsule& c : capsules.capsules) {
        if (c.joint >= kRightShoulder && c.joint <= kRightHand)
            continue;  // the reaching arm itself
        const double d = segment_distance(g, g, to_world(standing_ws, c.joint, c.a_ls),
                                          to_world(standing_ws, c.joint, c.b_ls));
        if (d - c.radius_m < options.body_gap_m) return false;
    }
    return true;
}

namespace {
const JointLimits& wrist_limits() {
    return joint_limits(kRightHand);
}  // order Z (flexion), Y (deviation)
}  // namespace

Quat ReachWorkspace::natural_rotation(const Vec3& goal_ws) const {
    const JointLimits& wrist = wrist_limits();
    EulerAngles bend = EulerAngles::Zero();
    for (int a = 0; a < 2; ++a) bend[a] = 0.5 * (wrist.min_rad[a] + wrist.max_rad[a]);
    return canonical(
        (neutral_hand(goal_ws - natural_elbow_ws(*this)) * quat_from_euler(bend, wrist.order))
            .normalized());
}

ReachParams sample_reach(std::uint64_t seed, std::uint64_t index, const SamplingOptions& o) {
    std::mt19937_64 rng(motion_seed(seed, index, kParamsStream));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
    ReachParams p;
    if (o.height_step_m > 0) {
        constexpr double kStepRounding = 1e-9;  // 2.00 - 1.50 is 5 steps, not 4.999
        const int steps = static_cast<int>(
            std::floor((o.max_height_m - o.min_height_m) / o.height_step_m + kStepRounding));
        p.height_m =
            o.min_height_m + o.height_step_m * std::uniform_int_distribution<int>(0, steps)(rng);
    } else {
        p.height_m = uniform(o.min_height_m, o.max_height_m);
    }
    p.velocity_mps = uniform(o.min_velocity_mps, o.max_velocity_mps);

    const ReachWorkspace ws = workspace_of(*make_skeleton(p.height_m), o);
    constexpr int kMaxTries = 10000;  // the region fills a good part of its box
    Vec3 goal = ws.shoulder_ws + Vec3(0, 0, 0.5 * ws.reach_m);
    for (int t = 0; t < kMaxTries; ++t) {
        const Vec3 g(uniform(ws.box_min_ws.x(), ws.box_max_ws.x()),
                     uniform(ws.box_min_ws.y(), ws.box_max_ws.y()),
                     uniform(ws.box_min_ws.z(), ws.box_max_ws.z()));
        if (ws.contains(g)) {
            goal = g;
            break;
        }
    }
    p.goal_ws = goal;

    const JointLimits& wrist = wrist_limits();
    const Quat base = neutral_hand(goal - natural_elbow_ws(ws));
    const double twist = deg_to_rad(uniform(-o.twist_range_deg, o.twist_range_deg));
    EulerAngles bend = EulerAngles::Zero();
    for (int a = 0; a < 2; ++a) {
        const double mid = 0.5 * (wrist.min_rad[a] + wrist.max_rad[a]);
        const double half = 0.5 * (wrist.max_rad[a] - wrist.min_rad[a]) * o.wrist_range_fraction;
        bend[a] = uniform(mid - half, mid + half);
    }
    // Twist about the fingers (hand -X) in the hand frame, then the wrist bend.
    p.goal_rot = canonical(
        (base * axis_rotation(0, twist) * quat_from_euler(bend, wrist.order)).normalized());
    return p;
}

}  // namespace reachdb
