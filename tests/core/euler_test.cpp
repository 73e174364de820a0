#include "core/euler.hpp"

#include <catch2/catch.hpp>
#include <random>

using namespace reachdb;

namespace {
// Float-free double arithmetic: round trips agree to near machine precision.
constexpr double kRotationEps = 1e-9;
const EulerOrder kAllOrders[] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
}  // namespace

TEST_CASE("euler decomposition reproduces the rotation in every order", "[core][euler]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (const EulerOrder& order : kAllOrders) {
        for (int i = 0; i < 200; ++i) {
            const EulerAngles a(angle(rng), angle(rng) / 2, angle(rng));
            const Quat q = quat_from_euler(a, order);
            const EulerAngles back = euler_from_quat(q, order);
            CHECK(quat_from_euler(back, order).angularDistance(q) < kRotationEps);
            CHECK(std::abs(back[1]) <= kPi / 2 + kRotationEps);
            CHECK((back - a).cwiseAbs().maxCoeff() < 1e-7);
        }
    }
}

TEST_CASE("euler decomposition at gimbal lock still reproduces the rotation", "[core][euler]") {
    for (const EulerOrder& order : kAllOrders)
        for (double middle : {kPi / 2, -kPi / 2}) {
            const Quat q = quat_from_euler(EulerAngles(0.3, middle, -0.7), order);
            const EulerAngles back = euler_from_quat(q, order);
            CHECK(quat_from_euler(back, order).angularDistance(q) < 1e-6);
        }
}

TEST_CASE("euler angles near a previous frame unwrap past 180 degrees", "[core][euler]") {
    const EulerOrder zxy = {2, 0, 1};
    EulerAngles previous = EulerAngles::Zero();
    // A steady spin about Z through several turns must come out as a ramp.
    for (int step = 1; step <= 100; ++step) {
        const double z = step * 0.1;
        const Quat q = quat_from_euler(EulerAngles(z, 0.2, -0.1), zxy);
        const EulerAngles a = euler_from_quat_near(q, zxy, previous);
        CHECK(a[0] == Approx(z).margin(1e-9));
        CHECK(quat_from_euler(a, zxy).angularDistance(q) < kRotationEps);
        previous = a;
    }
}

TEST_CASE("invalid euler orders are recognised", "[core][euler]") {
    CHECK(is_valid_order({2, 0, 1}));
    CHECK_FALSE(is_valid_order({0, 0, 1}));
    CHECK_FALSE(is_valid_order({0, 3, 1}));
}
