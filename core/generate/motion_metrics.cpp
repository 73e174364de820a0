#include "core/generate/motion_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "core/generate/clearance.hpp"
#include "core/generate/min_jerk.hpp"
#include "core/joint_limits.hpp"
#include "core/text.hpp"

namespace reachdb {

Result<std::vector<Vec3>> palm_trajectory_ws(const Skeleton& skeleton, const Motion& motion) {
    std::vector<Vec3> palm;
    palm.reserve(motion.frames.size());
    for (const PoseVector& v : motion.frames) {
        auto pose = unpack_pose(v);
        REACHDB_TRY(pose);
        palm.push_back(palm_position_ws(skeleton, forward_kinematics(skeleton, *pose)));
    }
    return palm;
}

namespace {
// The largest limit_violation_rad (core/joint_limits.hpp) over the joints of
// every frame, computed only where it can matter. A principal Euler
// decomposition inside the box is no violation. Outside it, the exact
// violation is the smaller over two equivalent angle triples, so at most the
// excess of the principal one turned nearest the range centre (as
// joint_limits.cpp turns it; away from gimbal lock it is not redistributed):
// a bound without further trigonometry. The exact search (two more Euler
// decompositions and cosines per joint) then runs in order of falling bound
// and stops once no bound exceeds the largest violation found; the result is
// the same maximum.
class LimitViolationMax {
  public:
    void add_pose(const Pose& pose) {
        for (int j = 0; j < kJointCount; ++j) {
            if (clearly_inside_limits(j, pose.local[j])) continue;
            const JointLimits& l = joint_limits(j);
            const EulerAngles a = euler_from_quat(pose.local[j], l.order);
            if ((a.array() >= l.min_rad.array()).all() && (a.array() <= l.max_rad.array()).all())
                continue;
            candidates_.push_back({bound_rad(l, a), j, pose.local[j]});
        }
    }

    double max_rad() {
        // A heap, not a sort: usually only the first few are taken.
        const auto by_bound = [](const Candidate& x, const Candidate& y) {
            return x.bound_rad < y.bound_rad;
        };
        std::make_heap(candidates_.begin(), candidates_.end(), by_bound);
        double worst = 0;
        for (auto end = candidates_.end(); end != candidates_.begin(); --end) {
            const Candidate& c = candidates_.front();
            if (c.bound_rad <= worst) break;
            worst = std::max(worst, limit_violation_rad(c.joint, c.local));
            std::pop_heap(candidates_.begin(), end, by_bound);
        }
        return worst;
    }

  private:
    struct Candidate {
        double bound_rad;
        int joint;
        Quat local;
    };

    // The bound, padded by kBoundRoundingRad for rounding; infinite near gimbal lock.
    static double bound_rad(const JointLimits& l, const EulerAngles& a) {
        // |cos| of the middle angle stays above 0.07 here, far from the 1e-3 at
        // which joint_limits.cpp redistributes the outer angles.
        constexpr double kFarFromLockRad = 1.5;
        // The bound is computed apart from joint_limits.cpp's own sums; a few
        // ulp of difference must not let a larger violation be skipped.
        constexpr double kBoundRoundingRad = 1e-12;
        if (!(std::abs(a[1]) < kFarFromLockRad)) return INFINITY;
        double excess = 0;
        for (int i = 0; i < 3; ++i) {
            const double centre = 0.5 * (l.min_rad[i] + l.max_rad[i]);
            const double turned =
                a[i] + 2.0 * kPi * std::round((centre - a[i]) / (2.0 * kPi));  // nearest turn
            excess = std::max({excess, l.min_rad[i] - turned, turned - l.max_rad[i]});
        }
        return excess + kBoundRoundingRad;
    }

    std::vector<Candidate> candidates_;
};
}  // namespace

Result<MotionMetrics> measure_motion(const ReachBody& body, const Motion& motion) {
    if (motion.frames.size() < 2)
        return Error{cat("motion has ", motion.frames.size(), " frames: at least 2 are needed")};
    if (!(motion.fps > 0)) return Error{cat("motion fps ", motion.fps, " must be positive")};
    const Skeleton& s = body.skeleton;
    MotionMetrics m;
    m.min_clearance_m = INFINITY;
    m.max_foot_slide_m = 0;
    LimitViolationMax limits;
    Clearance closest;  // the previous frame's closest pair, measured first
    m.com_margin_m = INFINITY;
    std::vector<Vec3> palm;
    palm.reserve(motion.frames.size());
    std::array<Vec3, 4> contacts0;
    contacts0.fill(Vec3::Zero());
    WorldPose last;
    for (std::size_t f = 0; f < motion.frames.size(); ++f) {
        auto pose = unpack_pose(motion.frames[f]);
        REACHDB_TRY(pose);
        const WorldPose w = forward_kinematics(s, *pose);
        palm.push_back(palm_position_ws(s, w));
        closest = fast_min_clearance(body.capsules, capsules_ws(body.capsules, w), closest);
        m.min_clearance_m = std::min(m.min_clearance_m, closest.distance_m);
        limits.add_pose(*pose);
        m.com_margin_m = std::min(m.com_margin_m, support_margin_m(body, centre_of_mass_ws(s, w)));
        const auto contacts = foot_contacts_ws(body, w);
        if (f == 0) contacts0 = contacts;
        for (int c = 0; c < 4; ++c)
            m.max_foot_slide_m = std::max(m.max_foot_slide_m, (contacts[c] - contacts0[c]).norm());
        last = w;
    }
    m.limit_violation_rad = limits.max_rad();
    m.hand_position_error_m = (palm.back() - motion.params.goal_ws).norm();
    m.hand_rotation_error_rad =
        rotation_angle_between(palm_rotation_ws(last), motion.params.goal_rot);
    double length = 0;
    for (std::size_t i = 1; i < palm.size(); ++i) length += (palm[i] - palm[i - 1]).norm();
    const double straight = (palm.back() - palm.front()).norm();
    constexpr double kNoTravelM = 1e-6;  // a reach that does not move has no straightness
    m.path_straightness = straight > kNoTravelM ? length / straight : 1.0;
    const Vec3 to_goal = motion.params.goal_ws - mid_eye_ws(s, last);
    m.head_goal_angle_rad =
        std::acos(std::clamp(head_forward_ws(last).dot(to_goal.normalized()), -1.0, 1.0));
    m.peak_hand_speed_mps = 0;
    for (std::size_t i = 1; i < palm.size(); ++i)
        m.peak_hand_speed_mps =
            std::max(m.peak_hand_speed_mps, (palm[i] - palm[i - 1]).norm() * motion.fps);
    m.end_hand_speed_mps = (palm.back() - palm[palm.size() - 2]).norm() * motion.fps;
    const double fps3 = motion.fps * motion.fps * motion.fps;
    double jerk2 = 0;
    int n = 0;
    for (std::size_t i = 0; i + 3 < palm.size(); ++i, ++n)
        jerk2 += ((palm[i + 3] - 3 * palm[i + 2] + 3 * palm[i + 1] - palm[i]) * fps3).squaredNorm();
    m.jerk_mps3 = n > 0 ? std::sqrt(jerk2 / n) : 0.0;
    return m;
}

SpeedProfile measure_speed_profile(const std::vector<Vec3>& palm, double fps, double start_s,
                                   double travel_s, double planned_peak_mps) {
    SpeedProfile p;
    if (palm.size() < 3 || !(travel_s > 0) || !(fps > 0)) return p;
    double length = 0;
    for (std::size_t i = 1; i < palm.size(); ++i) length += (palm[i] - palm[i - 1]).norm();
    const double dt = 1.0 / fps;
    auto ideal_arc = [&](double t) { return length * min_jerk_fraction((t - start_s) / travel_s); };
    double ideal_peak = 0;
    for (std::size_t i = 1; i + 1 < palm.size(); ++i) {
        const double t = static_cast<double>(i) * dt;
        const double speed = (palm[i + 1] - palm[i - 1]).norm() / (2 * dt);
        const double ideal = (ideal_arc(t + dt) - ideal_arc(t - dt)) / (2 * dt);
        p.peak_speed_mps = std::max(p.peak_speed_mps, speed);
        ideal_peak = std::max(ideal_peak, ideal);
        p.max_deviation_fraction =
            std::max(p.max_deviation_fraction, std::abs(speed - ideal) / planned_peak_mps);
    }
    p.peak_error_fraction = ideal_peak > 0 ? p.peak_speed_mps / ideal_peak - 1 : 0;
    return p;
}

}  // namespace reachdb
