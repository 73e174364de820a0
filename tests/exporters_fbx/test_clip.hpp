#pragma once
// A seeded synthetic clip that exercises every channel the writers emit:
// every joint turns, the hips travel in x, y and z and spin past 180 degrees
// about Y (so Euler curves must be unwrapped to stay continuous).
#include <cstdint>
#include <vector>

#include "core/pose.hpp"
#include "core/skeleton.hpp"

namespace reachdb::test {

std::vector<Pose> make_test_clip(const Skeleton& skeleton, int frame_count, std::uint32_t seed);

}  // namespace reachdb::test
