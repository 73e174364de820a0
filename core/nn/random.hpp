#pragma once
// Seeded, platform-independent randomness for the networks: a counter-based
// hash (SplitMix64, Steele et al. 2014) so that any draw can be computed
// from (seed, stream, index) in any order and on any thread, which keeps
// training deterministic for a given seed whatever the thread schedule.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <utility>

namespace reachdb::nn {

inline std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

inline std::uint64_t hash_combine(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
    return splitmix64(splitmix64(seed ^ splitmix64(stream)) + index);
}

// Uniform in [0, 1) with 24 bits, exactly representable as float.
inline float uniform_float(std::uint64_t h) { return float(h >> 40) * (1.0f / 16777216.0f); }

// A sequential generator on the same hash, for shuffles and initialisation.
class Rng {
public:
    explicit Rng(std::uint64_t seed, std::uint64_t stream = 0) : seed_(seed), stream_(stream) {}
    std::uint64_t next() { return hash_combine(seed_, stream_, counter_++); }
    double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
    // Standard normal by Box-Muller; 1 - uniform() keeps the log argument > 0.
    double normal() {
        const double u1 = 1.0 - uniform(), u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
    // Uniform integer in [0, n); the modulo bias, below n / 2^64, is negligible here.
    std::uint64_t below(std::uint64_t n) { return next() % n; }

private:
    std::uint64_t seed_, stream_, counter_ = 0;
};

// Fisher-Yates shuffle with the generator above (std::shuffle's result is
// implementation-defined; this one is the same on every platform).
template <class T>
void shuffle(std::span<T> items, Rng& rng) {
    for (std::size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[rng.below(i)]);
}

}  // namespace reachdb::nn
