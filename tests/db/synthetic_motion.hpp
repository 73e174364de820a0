#pragma once
// Seeded synthetic motions for the database tests, the test writer and the
// benchmark: plausible parameters and metrics, random unit-quaternion poses.
// Not reach motions; only their shape and ranges matter to the store.
#include <cmath>
#include <cstdint>
#include <random>

#include "core/motion.hpp"

namespace reachdb::testing {

// A random pose vector: root near standing height, random unit quaternions with w >= 0.
inline PoseVector random_pose(std::mt19937_64& rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    Pose pose;
    pose.root_ws = Vec3(u(rng), 0.95 + u(rng), u(rng));
    for (auto& q : pose.local) q = Quat(n(rng), n(rng), n(rng), n(rng)).normalized();
    return pack_pose(pose);
}

// Goal positions inside a box in front of and around the body (metres, start frame).
inline Vec3 random_goal(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> x(-0.8, 0.8), y(0.3, 2.0), z(-0.2, 0.9);
    return Vec3(x(rng), y(rng), z(rng));
}

inline ReachParams random_params(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> h(1.50, 1.95), v(0.5, 2.0);
    std::normal_distribution<double> n(0.0, 1.0);
    ReachParams p;
    // Heights in 1 cm steps, as a sweep grid would give them.
    p.height_m = std::round(h(rng) * 100.0) / 100.0;
    p.velocity_mps = v(rng);
    p.goal_ws = random_goal(rng);
    p.goal_rot = canonical(Quat(n(rng), n(rng), n(rng), n(rng)).normalized());
    return p;
}

inline MotionMetrics random_metrics(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    MotionMetrics m;
    m.hand_position_error_m = 0.02 * u(rng);
    m.hand_rotation_error_rad = 0.2 * u(rng);
    m.min_clearance_m = 0.1 * u(rng) - 0.01;
    m.max_foot_slide_m = 0.01 * u(rng);
    m.limit_violation_rad = u(rng) < 0.8 ? 0.0 : 0.05 * u(rng);
    m.com_margin_m = 0.05 * u(rng);
    m.jerk_mps3 = 50.0 * u(rng);
    m.path_straightness = 1.0 + 0.3 * u(rng);
    return m;
}

// A motion with 11 keyframes and dense_frames dense frames.
inline Motion random_motion(std::mt19937_64& rng, int dense_frames) {
    Motion m;
    m.source = MotionSource::kGroundTruth;
    m.params = random_params(rng);
    m.fps = 30;
    m.duration_s = dense_frames > 1 ? (dense_frames - 1) / m.fps : 1.0;
    for (int k = 0; k < kKeyframeCount; ++k) m.keyframes.push_back(random_pose(rng));
    for (int f = 0; f < dense_frames; ++f) m.frames.push_back(random_pose(rng));
    m.metrics = random_metrics(rng);
    return m;
}

}  // namespace reachdb::testing
