// Throughput and quality of the ground-truth reach generator over N motions.
// usage: generate_bench [count=10000] [threads=0 (all)] [seed=1] [worst=0] [baseline]
// (worst N: also list the N motions furthest off the minimum-jerk speed
// profile; baseline: the generator before detours, waypoint catch-up, jump
// splitting and the speed check, for an A/B under the same machine load)
// Figures on docs/RESULTS.md ("Generator") come from this program.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/generate/batch.hpp"
#include "core/generate/motion_metrics.hpp"

using namespace reachdb;

namespace {
struct Series {
    std::vector<double> v;
    void add(double x) { v.push_back(x); }
    double quantile(double q) {
        if (v.empty()) return NAN;
        std::sort(v.begin(), v.end());
        return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
    }
    double max() { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); }
    double min() { return v.empty() ? NAN : *std::min_element(v.begin(), v.end()); }
};
void row(const char* name, Series& s, double scale, const char* unit) {
    std::printf("  %-28s median %9.4f  p99 %9.4f  max %9.4f  min %9.4f %s\n", name,
                s.quantile(0.5) * scale, s.quantile(0.99) * scale, s.max() * scale, s.min() * scale,
                unit);
}
}  // namespace

int main(int argc, char** argv) {
    const std::uint64_t count = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 10000;
    const int threads = argc > 2 ? std::atoi(argv[2]) : 0;
    const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;
    const int worst_count = argc > 4 ? std::atoi(argv[4]) : 0;
    const bool baseline = argc > 5 && std::string(argv[5]) == "baseline";
    struct Worst {
        double deviation;
        std::uint64_t index;
        PathKind kind;
        double straightness, duration_s, velocity_mps;
    };
    std::vector<Worst> worst;
    constexpr std::uint64_t kChunk = 1000;  // bounds memory: frames are dropped after measuring

    std::array<int, kRejectReasonCount> rejected{};
    int accepted = 0, planned = 0, detoured = 0, validation = 0;
    Series pos, rot, clearance, slide, limit, com, jerk, straight_s, straight_d, straight_p,
        straight_b, peak, deviation, deviation_s, deviation_d, deviation_p, duration;
    std::map<double, std::unique_ptr<ReachBody>> bodies;
    double seconds = 0, cpu_seconds = 0;  // wall clock; CPU time of all threads
    std::uint64_t checksum =
        1469598103934665603ull;  // FNV-1a over every stored float: same seed, same bytes
    auto hash = [&](const std::vector<PoseVector>& poses) {
        for (const PoseVector& v : poses)
            for (const unsigned char* b = reinterpret_cast<const unsigned char*>(v.data());
                 b != reinterpret_cast<const unsigned char*>(v.data() + v.size()); ++b)
                checksum = (checksum ^ *b) * 1099511628211ull;
    };
    for (std::uint64_t first = 0; first < count; first += kChunk) {
        BatchOptions o;
        o.seed = seed;
        o.first_index = first;
        o.count = std::min(kChunk, count - first);
        o.threads = threads;
        if (baseline) {
            constexpr double kOff = 1e9;  // a bound nothing reaches
            o.generate.planner.detour_steps = 0;
            o.generate.planner.catch_up_iterations = 0;
            o.generate.planner.max_waypoint_jump = kOff;
            o.generate.max_speed_deviation = kOff;
        }
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        auto items = generate_batch(o);
        seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        cpu_seconds += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        if (!items) {
            std::fprintf(stderr, "generate_bench: %s\n", items.error().message.c_str());
            return 2;
        }
        for (const BatchItem& it : *items) {
            validation += it.validation;
            if (!it.outcome.accepted()) {
                ++rejected[static_cast<int>(it.outcome.rejected().reason)];
                continue;
            }
            ++accepted;
            const Motion& m = it.outcome.motion();
            hash(m.keyframes);
            hash(m.frames);
            const MotionMetrics& q = m.metrics;
            pos.add(q.hand_position_error_m);
            rot.add(q.hand_rotation_error_rad);
            clearance.add(q.min_clearance_m);
            slide.add(q.max_foot_slide_m);
            limit.add(q.limit_violation_rad);
            com.add(q.com_margin_m);
            jerk.add(q.jerk_mps3);
            duration.add(m.duration_s);
            const PathKind kind = it.outcome.path_kind;
            planned += kind == PathKind::kPlanned;
            detoured += kind == PathKind::kDetour;
            (kind == PathKind::kPlanned  ? straight_p
             : kind == PathKind::kDetour ? straight_d
                                         : straight_s)
                .add(q.path_straightness);
            if (kind != PathKind::kStraight) straight_b.add(q.path_straightness);
            auto& body = bodies[m.params.height_m];
            if (!body) body = std::make_unique<ReachBody>(*make_reach_body(m.params.height_m));
            const auto palm = *palm_trajectory_ws(body->skeleton, m);
            double length = 0;
            for (std::size_t i = 1; i < palm.size(); ++i) length += (palm[i] - palm[i - 1]).norm();
            const ReachTiming& t = it.outcome.timing;
            const SpeedProfile sp =
                measure_speed_profile(palm, m.fps, t.lead_s, t.hand_s, t.peak_speed_mps(length));
            peak.add(sp.peak_error_fraction);
            deviation.add(sp.max_deviation_fraction);
            (kind == PathKind::kPlanned  ? deviation_p
             : kind == PathKind::kDetour ? deviation_d
                                         : deviation_s)
                .add(sp.max_deviation_fraction);
            if (worst_count > 0)
                worst.push_back({sp.max_deviation_fraction, it.index, kind, q.path_straightness,
                                 m.duration_s, m.params.velocity_mps});
        }
    }
    const int total = static_cast<int>(count);
    std::printf("generate_bench: %d motions, seed %llu, threads %d\n", total,
                static_cast<unsigned long long>(seed), threads);
    std::printf("  accepted %d (%.1f %%), generated in %.2f s: %.0f motions/s, %.0f accepted/s\n",
                accepted, 100.0 * accepted / total, seconds, total / seconds, accepted / seconds);
    // On a shared machine the wall clock counts other jobs' time too; CPU
    // time per motion says what the cores would do if they were free.
    std::printf(
        "  CPU time %.2f s: %.3f ms per motion per core; on 2 free cores about %.0f accepted/s\n",
        cpu_seconds, 1000 * cpu_seconds / total, 2 * accepted / cpu_seconds);
    std::printf("  checksum of all keyframes and frames %016llx\n",
                static_cast<unsigned long long>(checksum));
    std::printf(
        "  validation split %d (%.1f %%); detours %d (%.1f %% of accepted), planned (RRT) paths %d "
        "(%.1f %%)\n",
        validation, 100.0 * validation / total, detoured, 100.0 * detoured / std::max(accepted, 1),
        planned, 100.0 * planned / std::max(accepted, 1));
    for (int r = 0; r < kRejectReasonCount; ++r)
        std::printf("  rejected %-18s %6d (%.1f %%)\n",
                    std::string(reject_reason_name(RejectReason(r))).c_str(), rejected[r],
                    100.0 * rejected[r] / total);
    row("hand position error", pos, 1000, "mm");
    row("hand rotation error", rot, 180 / kPi, "deg");
    row("min clearance", clearance, 1000, "mm");
    row("max foot slide", slide, 1000, "mm");
    row("joint-limit violation", limit, 180 / kPi, "deg");
    row("COM margin", com, 1000, "mm");
    row("RMS palm jerk", jerk, 1, "m/s^3");
    row("duration", duration, 1, "s");
    row("straightness (straight line)", straight_s, 1, "");
    row("straightness (detour)", straight_d, 1, "");
    row("straightness (planned)", straight_p, 1, "");
    row("straightness (all blocked)", straight_b, 1, "");
    row("peak speed error", peak, 100, "% (vs ideal bell at the frames)");
    row("speed vs min-jerk, max dev", deviation, 100, "% of requested peak");
    row("  straight line", deviation_s, 100, "%");
    row("  detour", deviation_d, 100, "%");
    row("  planned", deviation_p, 100, "%");
    std::sort(worst.begin(), worst.end(),
              [](const Worst& a, const Worst& b) { return a.deviation > b.deviation; });
    static const char* const kKindNames[] = {"straight", "detour", "planned"};
    for (int k = 0; k < worst_count && k < static_cast<int>(worst.size()); ++k)
        std::printf(
            "  worst speed %2d: index %llu %s, deviation %.1f %%, straightness %.4f, %.2f s at "
            "%.2f m/s\n",
            k + 1, static_cast<unsigned long long>(worst[k].index),
            kKindNames[static_cast<int>(worst[k].kind)], 100 * worst[k].deviation,
            worst[k].straightness, worst[k].duration_s, worst[k].velocity_mps);
    return 0;
}
