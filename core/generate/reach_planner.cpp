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
    if (!positive(rrt_range) || !positive(check_resolution))
        return Error{cat("RRT range ", rrt_range, " and check resolution ", check_resolution,
                         " must be positive")};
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

StraightTrack track_straight_line(const ReachBody& body, const ActiveConfig& start,
                                  const IkTarget& goal, const ActiveConfig& comfort,
                                  const IkOptions& ik, const PlannerOptions& o,
                                  const StateConstraints& c) {
    StraightTrack t;
    const BodyState st = pose_body(body, start);
    const Vec3 palm0 = palm_position_ws(body.skeleton, st.world);
    const Quat rot0 = palm_rotation_ws(st.world);
    const double distance = (goal.palm_ws - palm0).norm();
    constexpr int kMinWaypoints = 6;  // even short reaches turn the hand gradually
    const int n =
        std::max(kMinWaypoints, static_cast<int>(std::ceil(distance / o.waypoint_spacing_m)));
    t.configs.reserve(n + 1);
    t.configs.push_back(start);
    ActiveConfig q = start;
    // Waypoints need not be exact: a few IK iterations each, loose tolerances.
    IkOptions loose = ik;
    loose.position_tolerance_m = 0.25 * o.tracking_tolerance_m;
    loose.rotation_tolerance_rad = deg_to_rad(0.5);
    for (int k = 1; k <= n; ++k) {
        const double s = double(k) / n;
        IkTarget target = goal;
        target.palm_ws = palm0 + s * (goal.palm_ws - palm0);
        target.hand_ws = rot0.slerp(s, goal.hand_ws);
        IkResult r =
            k < n ? solve_whole_body_ik(body, target, q, comfort, loose, o.tracking_iterations)
                  : solve_whole_body_ik(body, target, q, comfort, ik);
        q = r.config;
        if (k < n) {
            t.on_line = t.on_line && r.position_error_m <= o.tracking_tolerance_m;
            t.all_valid = t.all_valid && check_state(body, q, c).valid;
        } else {
            t.goal = r;
        }
        t.configs.push_back(q);
    }
    return t;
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
