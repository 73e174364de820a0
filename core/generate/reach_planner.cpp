#include "core/generate/reach_planner.hpp"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <random>

#include "core/generate/clearance.hpp"
#include "core/joint_limits.hpp"
#include "core/text.hpp"

namespace reachdb {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// OMPL's own RNGs draw their seeds from one process-wide generator, so under
// threads the seed a planner gets depends on scheduling. This sampler owns a
// generator seeded from the motion, which makes RRT-Connect (whose only
// randomness is its state sampler) reproducible per motion.
class SeededSampler : public ob::StateSampler {
  public:
    SeededSampler(const ob::StateSpace* space, const ActiveConfig& lower, const ActiveConfig& upper,
                  std::uint64_t seed)
        : ob::StateSampler(space), lower_(lower), upper_(upper), rng_(seed) {}

    void sampleUniform(ob::State* state) override {
        double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
        for (int k = 0; k < kActiveDofs; ++k)
            v[k] = lower_[k] + uniform_(rng_) * (upper_[k] - lower_[k]);
    }
    void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
        double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
        const double* n = near->as<ob::RealVectorStateSpace::StateType>()->values;
        for (int k = 0; k < kActiveDofs; ++k)
            v[k] = std::clamp(n[k] + (2 * uniform_(rng_) - 1) * distance, lower_[k], upper_[k]);
    }
    void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
        double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
        const double* m = mean->as<ob::RealVectorStateSpace::StateType>()->values;
        std::normal_distribution<double> normal(0.0, stddev);
        for (int k = 0; k < kActiveDofs; ++k)
            v[k] = std::clamp(m[k] + normal(rng_), lower_[k], upper_[k]);
    }

  private:
    ActiveConfig lower_, upper_;
    std::mt19937_64 rng_;
    std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

ActiveConfig to_config(const ob::State* s) {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    ActiveConfig q;
    for (int k = 0; k < kActiveDofs; ++k) q[k] = v[k];
    return q;
}

void from_config(const ActiveConfig& q, ob::State* s) {
    double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int k = 0; k < kActiveDofs; ++k) v[k] = q[k];
}

bool segment_valid(const ReachBody& body, const ActiveConfig& a, const ActiveConfig& b,
                   double resolution, const StateConstraints& c) {
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / resolution)));
    for (int i = 1; i <= steps; ++i)
        if (!check_state(body, a + (b - a) * (double(i) / steps), c).valid) return false;
    return true;
}

void silence_ompl() {
    static std::once_flag once;
    std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
}
}  // namespace

Status PlannerOptions::validate() const {
    auto positive = [](double v) { return std::isfinite(v) && v > 0; };
    if (!positive(waypoint_spacing_m) || waypoint_spacing_m > 0.5)
        return Error{
            cat("waypoint spacing ", waypoint_spacing_m, " m is out of range: valid is (0, 0.5]")};
    if (tracking_iterations < 1 || tracking_iterations > 1000)
        return Error{cat("tracking iterations ", tracking_iterations,
                         " is out of range: valid is 1 to 1000")};
    if (!positive(tracking_tolerance_m))
        return Error{cat("tracking tolerance ", tracking_tolerance_m, " m must be positive")};
    if (rrt_max_iterations < 1 || rrt_max_iterations > 10000000)
        return Error{cat("RRT iteration budget ", rrt_max_iterations,
                         " is out of range: valid is 1 to 10000000")};
    if (!positive(max_waypoint_jump))
        return Error{cat("largest waypoint jump ", max_waypoint_jump, " must be positive")};
    if (!positive(rrt_range) || !positive(check_resolution))
        return Error{cat("RRT range ", rrt_range, " and check resolution ", check_resolution,
                         " must be positive")};
    if (detour_directions < 0 || detour_directions > 64 || detour_steps < 0 || detour_steps > 64 ||
        catch_up_iterations < 0 || catch_up_iterations > 1000)
        return Error{cat("detour directions ", detour_directions, " and steps ", detour_steps,
                         " must be within 0 to 64, catch-up iterations ", catch_up_iterations,
                         " within 0 to 1000")};
    if (!std::isfinite(max_detour_fraction) || max_detour_fraction < 0 || max_detour_fraction > 2 ||
        !std::isfinite(min_max_detour_m) || min_max_detour_m < 0 || min_max_detour_m > 1)
        return Error{cat("largest detour ", max_detour_fraction, " of the line, at least ",
                         min_max_detour_m, " m, is out of range: valid is 0 to 2 and 0 to 1 m")};
    if (shortcut_attempts < 0 || smoothing_passes < 0 || smoothing_passes > 8)
        return Error{cat("shortcut attempts ", shortcut_attempts,
                         " must be >= 0 and smoothing passes ", smoothing_passes,
                         " within 0 to 8")};
    return {};
}

StateCheck check_state(const ReachBody& body, const ActiveConfig& q, const StateConstraints& c) {
    const BodyState st = pose_body(body, q);
    StateCheck r;
    r.feet_planted = st.feet_planted;
    r.com_margin_m = support_margin_m(body, centre_of_mass_ws(body.skeleton, st.world));
    r.leg_limit_violation_rad = leg_limit_violation_rad(body, q);
    r.valid = r.feet_planted && r.com_margin_m >= c.min_com_margin_m &&
              r.leg_limit_violation_rad <= c.leg_limit_tolerance_rad;
    // The clearance is the costly part: only measured when the rest holds.
    r.clearance_m =
        r.valid ? fast_min_clearance(body.capsules, capsules_ws(body.capsules, st.world)).distance_m
                : -INFINITY;
    r.valid = r.valid && r.clearance_m >= c.clearance_margin_m;
    return r;
}

Vec3 PalmCurve::at(double s) const {
    if (!via) return from + s * (to - from);
    return (1 - s) * (1 - s) * from + 2 * s * (1 - s) * *via + s * s * to;
}

double PalmCurve::length_m() const {
    if (!via) return (to - from).norm();
    constexpr int kSegments = 32;  // chord sum of a gentle Bezier: within 0.1 %
    double length = 0;
    for (int k = 0; k < kSegments; ++k)
        length += (at((k + 1.0) / kSegments) - at(double(k) / kSegments)).norm();
    return length;
}

StraightTrack track_straight_line(const ReachBody& body, const ActiveConfig& start,
                                  const IkTarget& goal, const ActiveConfig& comfort,
                                  const IkOptions& ik, const PlannerOptions& o,
                                  const StateConstraints& c) {
    const Vec3 palm0 = palm_position_ws(body.skeleton, pose_body(body, start).world);
    return track_palm_curve(body, start, goal, comfort, ik, o, c,
                            PalmCurve{palm0, goal.palm_ws, {}}, false);
}

StraightTrack track_palm_curve(const ReachBody& body, const ActiveConfig& start,
                               const IkTarget& goal, const ActiveConfig& comfort,
                               const IkOptions& ik, const PlannerOptions& o,
                               const StateConstraints& c, const PalmCurve& curve,
                               bool stop_when_invalid) {
    StraightTrack t;
    const Quat rot0 = palm_rotation_ws(pose_body(body, start).world);
    constexpr int kMinWaypoints = 6;  // even short reaches turn the hand gradually
    constexpr int kMaxPieces = 16;    // intermediate states of one jump, at most
    const int n = std::max(kMinWaypoints,
                           static_cast<int>(std::ceil(curve.length_m() / o.waypoint_spacing_m)));
    t.configs.reserve(n + 1);
    t.configs.push_back(start);
    ActiveConfig q = start;
    // Waypoints need not be exact: a few IK iterations each, loose tolerances.
    IkOptions loose = ik;
    loose.position_tolerance_m = 0.25 * o.tracking_tolerance_m;
    loose.rotation_tolerance_rad = deg_to_rad(0.5);
    auto target_at = [&](double s) {
        IkTarget target = goal;
        target.palm_ws = curve.at(s);
        target.hand_ws = rot0.slerp(s, goal.hand_ws);
        return target;
    };
    for (int k = 1; k <= n; ++k) {
        const double s = double(k) / n;
        const IkTarget target = target_at(s);
        IkResult r =
            k < n ? solve_whole_body_ik(body, target, q, comfort, loose, o.tracking_iterations)
                  : solve_whole_body_ik(body, target, q, comfort, ik);
        if (k < n && r.position_error_m > o.tracking_tolerance_m && o.catch_up_iterations > 0)
            r = solve_whole_body_ik(body, target, r.config, comfort, loose, o.catch_up_iterations);
        // A large jump is made through intermediate states projected onto the path.
        const double jump = (r.config - q).cwiseAbs().maxCoeff();
        const int pieces =
            std::min(kMaxPieces, static_cast<int>(std::ceil(jump / o.max_waypoint_jump)));
        for (int j = 1; j < pieces; ++j) {
            const double f = double(j) / pieces;
            const IkResult b =
                solve_whole_body_ik(body, target_at((k - 1 + f) / n), q + f * (r.config - q),
                                    comfort, loose, o.tracking_iterations);
            t.on_line = t.on_line && b.position_error_m <= o.tracking_tolerance_m;
            t.all_valid = t.all_valid && check_state(body, b.config, c).valid;
            t.configs.push_back(b.config);
        }
        if (stop_when_invalid && !(t.on_line && t.all_valid)) return t;
        q = r.config;
        if (k < n) {
            t.on_line = t.on_line && r.position_error_m <= o.tracking_tolerance_m;
            t.all_valid = t.all_valid && check_state(body, q, c).valid;
            if (stop_when_invalid && !(t.on_line && t.all_valid)) return t;
        } else {
            t.goal = r;
        }
        t.configs.push_back(q);
    }
    return t;
}

std::optional<StraightTrack> track_detour(const ReachBody& body, const ActiveConfig& start,
                                          const IkTarget& goal, const ActiveConfig& comfort,
                                          const IkOptions& ik, const PlannerOptions& o,
                                          const StateConstraints& c) {
    const Vec3 from = palm_position_ws(body.skeleton, pose_body(body, start).world);
    const Vec3 chord = goal.palm_ws - from;
    const double length = chord.norm();
    constexpr double kShortestDetourM = 1e-3;  // no direction to go around
    if (length < kShortestDetourM || o.detour_directions < 1 || o.detour_steps < 1)
        return std::nullopt;
    const Vec3 d = chord / length;
    const Vec3 mid = from + 0.5 * chord;
    // First direction: horizontally away from the body's vertical axis (the
    // obstacle is the body), else forward; the others turn around the line.
    auto perpendicular = [&](const Vec3& v) -> Vec3 { return v - v.dot(d) * d; };
    Vec3 away = perpendicular(Vec3(mid.x(), 0, mid.z()));
    constexpr double kDegenerate = 1e-6;
    if (away.norm() < kDegenerate) away = perpendicular(Vec3::UnitZ());
    if (away.norm() < kDegenerate) away = perpendicular(Vec3::UnitX());
    const Vec3 e1 = away.normalized(), e2 = d.cross(e1);
    const double max_bulge = std::max(o.max_detour_fraction * length, o.min_max_detour_m);
    for (int step = 1; step <= o.detour_steps; ++step) {
        const double bulge = max_bulge * step / o.detour_steps;
        for (int k = 0; k < o.detour_directions; ++k) {
            // 0, +1, -1, +2, -2, ... steps around the line from e1.
            const int turn = (k + 1) / 2 * (k % 2 == 1 ? 1 : -1);
            const double angle = 2 * kPi * turn / o.detour_directions;
            const Vec3 u = std::cos(angle) * e1 + std::sin(angle) * e2;
            // A quadratic Bezier's control point lies twice the bulge off the chord.
            const PalmCurve curve{from, goal.palm_ws, mid + 2 * bulge * u};
            StraightTrack t = track_palm_curve(body, start, goal, comfort, ik, o, c, curve, true);
            if (t.on_line && t.all_valid && t.goal.converged &&
                check_state(body, t.goal.config, c).valid)
                return t;
        }
    }
    return std::nullopt;
}

std::vector<ActiveConfig> plan_joint_path(const ReachBody& body, const ActiveConfig& start,
                                          const ActiveConfig& goal, const PlannerOptions& o,
                                          const StateConstraints& c, std::uint64_t seed) {
    silence_ompl();
    auto space = std::make_shared<ob::RealVectorStateSpace>(kActiveDofs);
    ob::RealVectorBounds bounds(kActiveDofs);
    for (int k = 0; k < kActiveDofs; ++k) {
        bounds.setLow(k, body.lower[k]);
        bounds.setHigh(k, body.upper[k]);
    }
    space->setBounds(bounds);
    const ActiveConfig lower = body.lower, upper = body.upper;
    space->setStateSamplerAllocator([lower, upper, seed](const ob::StateSpace* s) {
        return std::make_shared<SeededSampler>(s, lower, upper, seed);
    });
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(
        [&](const ob::State* s) { return check_state(body, to_config(s), c).valid; });
    si->setStateValidityCheckingResolution(o.check_resolution / space->getMaximumExtent());
    si->setup();

    ob::ScopedState<> from(space), to(space);
    from_config(start, from.get());
    from_config(goal, to.get());
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(from, to);
    og::RRTConnect planner(si);
    planner.setRange(o.rrt_range);
    planner.setNearestNeighbors<ompl::NearestNeighborsLinear>();
    planner.setProblemDefinition(pdef);
    planner.setup();
    int iterations = 0;
    const ob::PlannerTerminationCondition budget(
        [&] { return ++iterations > o.rrt_max_iterations; });
    const ob::PlannerStatus status = planner.solve(budget);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) return {};
    const auto& solution = *pdef->getSolutionPath()->as<og::PathGeometric>();
    std::vector<ActiveConfig> path;
    for (std::size_t i = 0; i < solution.getStateCount(); ++i)
        path.push_back(to_config(solution.getState(i)));

    // Shortcutting with our own seeded generator (OMPL's PathSimplifier owns
    // an RNG seeded from the process-wide one).
    std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ull);
    for (int a = 0; a < o.shortcut_attempts && path.size() > 2; ++a) {
        const int n = static_cast<int>(path.size());
        int i = std::uniform_int_distribution<int>(0, n - 1)(rng);
        int k = std::uniform_int_distribution<int>(0, n - 1)(rng);
        if (i > k) std::swap(i, k);
        if (k - i < 2) continue;
        if (segment_valid(body, path[i], path[k], o.check_resolution, c))
            path.erase(path.begin() + i + 1, path.begin() + k);
    }
    // Chaikin corner cutting keeps the ends and rounds the corners; a pass
    // that would collide is dropped.
    for (int pass = 0; pass < o.smoothing_passes && path.size() > 2; ++pass) {
        std::vector<ActiveConfig> cut{path.front()};
        for (std::size_t i = 0; i + 1 < path.size(); ++i) {
            cut.push_back(0.75 * path[i] + 0.25 * path[i + 1]);
            cut.push_back(0.25 * path[i] + 0.75 * path[i + 1]);
        }
        cut.push_back(path.back());
        bool ok = true;
        for (std::size_t i = 0; ok && i + 1 < cut.size(); ++i)
            ok = segment_valid(body, cut[i], cut[i + 1], o.check_resolution, c);
        if (!ok) break;
        path = std::move(cut);
    }
    return path;
}

}  // namespace reachdb
