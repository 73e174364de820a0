// The yardstick of issue 13 ("natural as a person, not as a solver"): N
// ground-truth reaches and, with --model, the network chain's twin of each
// (the same request, post-processed as `reachdb synth` does), judged by
// core/generate/naturalness.hpp, with the guarantees the generator already
// gives (core/generate/motion_metrics.hpp). One table, one row per criterion
// of the "Measured" list: target, ground truth, synthesized, PASS/FAIL.
// Figures in docs/RESULTS.md come from this program.
// usage: naturalness_bench [--count 2000] [--seed 1] [--threads 1] [--hand right|left|both]
//                          [--model chain.rdbn [--no-ik]] [--json out.json]
// --no-ik: the chain's motions without the IK post-processing, to tell what
// the network does from what the post-processing does.
#include <omp.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/generate/batch.hpp"
#include "core/generate/motion_metrics.hpp"
#include "core/generate/naturalness.hpp"
#include "core/mirror.hpp"
#include "core/nn/ik_correction.hpp"
#include "core/nn/measured_synthesis.hpp"
#include "core/text.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/model_file.hpp"

using namespace reachdb;

namespace {
// Targets of issue 13, "Measured".
constexpr double kHeadGoalMedianDeg = 15, kHeadGoalP95Deg = 30;
constexpr double kGazeLeadsFraction = 0.90;
constexpr double kTrunkTowardFraction = 0.95;
constexpr double kEndSpeedMps = 0.03;
constexpr double kEndDriftM = 0.001;
// "No knee at exactly 0 deg": a knee within half a degree of straight reads
// as locked (float storage alone leaves ~1e-5 rad).
constexpr double kLockedKneeDeg = 0.5;
// "Knee flexion grows with lower goals": a clearly negative rank
// correlation between goal height and the last frame's knee flexion.
constexpr double kKneeGoalSpearman = -0.3;
// Guarantees the generator gives today (docs/generator.md; the eval's
// limit threshold, docs/network.md).
constexpr double kHandErrorM = 0.001, kHandRotationDeg = 0.5, kClearanceM = 0.005;
constexpr double kFootSlideM = 0.0001, kLimitDeg = 0.1, kStraightnessMedian = 1.01;
constexpr double kSpeedDeviation = 0.05;
constexpr std::uint64_t kChunk = 1000;  // bounds memory: frames are dropped after measuring

void die(const std::string& m) {
    std::fprintf(stderr, "naturalness_bench: %s\n", m.c_str());
    std::exit(2);
}

struct Sample {
    NaturalnessMetrics n;
    MotionMetrics q;
    double speed_deviation = 0;  // measure_speed_profile max_deviation_fraction
    double goal_height_h = 0;    // goal y / body height
};

double quantile(std::vector<double> v, double q) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

template <class F>
std::vector<double> column(const std::vector<Sample>& s, F f) {
    std::vector<double> v;
    for (const Sample& x : s)
        if (const double y = f(x); !std::isnan(y)) v.push_back(y);
    return v;
}

template <class F>
double fraction(const std::vector<Sample>& s, F f) {
    if (s.empty()) return NAN;
    double n = 0;
    for (const Sample& x : s) n += f(x) ? 1 : 0;
    return n / static_cast<double>(s.size());
}

// Ranks with ties averaged.
std::vector<double> ranks(const std::vector<double>& v) {
    std::vector<std::size_t> order(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
    std::vector<double> r(v.size());
    for (std::size_t i = 0; i < order.size();) {
        std::size_t j = i;
        while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
        for (std::size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * static_cast<double>(i + j);
        i = j + 1;
    }
    return r;
}

// Spearman's rank correlation: Pearson's on the ranks.
double spearman(const std::vector<double>& x, const std::vector<double>& y) {
    if (x.size() < 3) return NAN;
    const std::vector<double> rx = ranks(x), ry = ranks(y);
    const double n = static_cast<double>(x.size()), mean = 0.5 * (n - 1);
    double sxy = 0, sxx = 0, syy = 0;
    for (std::size_t i = 0; i < rx.size(); ++i) {
        sxy += (rx[i] - mean) * (ry[i] - mean);
        sxx += (rx[i] - mean) * (rx[i] - mean);
        syy += (ry[i] - mean) * (ry[i] - mean);
    }
    return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : NAN;
}

// Mean last-frame knee flexion (deg) of the lowest, middle and highest third of goals.
std::vector<double> knee_by_goal_tercile(std::vector<Sample> s) {
    std::sort(s.begin(), s.end(),
              [](const Sample& a, const Sample& b) { return a.goal_height_h < b.goal_height_h; });
    std::vector<double> means;
    for (int t = 0; t < 3; ++t) {
        const std::size_t lo = s.size() * t / 3, hi = s.size() * (t + 1) / 3;
        double sum = 0;
        for (std::size_t i = lo; i < hi; ++i) sum += s[i].n.knee_flexion_end_rad;
        means.push_back(hi > lo ? rad_to_deg(sum / static_cast<double>(hi - lo)) : NAN);
    }
    return means;
}

// One criterion: the figure for each source, and whether it meets the target.
struct Figure {
    std::string text;  // as printed
    double value = NAN;
    std::optional<bool> pass;  // none: not judged (no samples, or a reference figure)
};
struct Row {
    std::string criterion, target;
    Figure truth, synth;
};

std::string pass_text(const std::optional<bool>& p) { return !p ? "" : *p ? "PASS" : "FAIL"; }

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

std::string json_number(double v) { return std::isfinite(v) ? cat(v) : "null"; }

std::string json_figure(const Figure& f) {
    return cat("{\"text\": ", json_string(f.text), ", \"value\": ", json_number(f.value),
               ", \"pass\": ",
               !f.pass   ? "null"
               : *f.pass ? "true"
                         : "false",
               "}");
}

// The criteria and the guarantees, each for both sources; the
// ground truth's p95 sets the synthesized first-step knee bound.
std::vector<Row> criteria_rows(const std::vector<Sample>& gt, const std::vector<Sample>& syn) {
    std::vector<Row> rows;
    const auto add = [&](std::string criterion, std::string target, auto figure) {
        rows.push_back({std::move(criterion), std::move(target), figure(gt), figure(syn)});
    };
    const auto none = [](const std::vector<Sample>& s) { return s.empty(); };
    const auto deg = [](double rad) { return rad_to_deg(rad); };
    const auto pct = [](double f) { return cat(std::round(1000 * f) / 10, " %"); };
    const auto fixed = [](double v, int digits) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.*f", digits, v);
        return std::string(buf);
    };

    add("head-to-goal angle at the end, deg (median / p95)",
        cat("<= ", kHeadGoalMedianDeg, " / <= ", kHeadGoalP95Deg), [&](const auto& s) {
            if (none(s)) return Figure{};
            const auto v =
                column(s, [&](const Sample& x) { return deg(x.n.head_goal_angle_end_rad); });
            const double med = quantile(v, 0.5), p95 = quantile(v, 0.95);
            return Figure{fixed(med, 1) + " / " + fixed(p95, 1), med,
                          med <= kHeadGoalMedianDeg && p95 <= kHeadGoalP95Deg};
        });
    add("gaze onset before hand onset, share of motions", cat(">= ", pct(kGazeLeadsFraction)),
        [&](const auto& s) {
            if (none(s)) return Figure{};
            const double f = fraction(s, [](const Sample& x) { return x.n.gaze_leads; });
            return Figure{pct(f), f, f >= kGazeLeadsFraction};
        });
    add("trunk lean toward the goal (within 90 deg), share of leans > 5 deg",
        cat(">= ", pct(kTrunkTowardFraction)), [&](const auto& s) {
            std::vector<Sample> leaning;
            for (const Sample& x : s)
                if (x.n.trunk_lean_rad >= kTrunkLeanJudgedRad) leaning.push_back(x);
            if (leaning.empty()) return Figure{none(s) ? "" : "no lean > 5 deg", NAN, {}};
            const double f = fraction(
                leaning, [](const Sample& x) { return x.n.trunk_lean_goal_angle_rad <= kPi / 2; });
            return Figure{cat(pct(f), " of ", leaning.size()), f, f >= kTrunkTowardFraction};
        });
    add("free arm within 20 deg of vertical or in counter-motion every frame, share", "100 %",
        [&](const auto& s) {
            if (none(s)) return Figure{};
            const double f = fraction(s, [](const Sample& x) { return x.n.free_arm_natural; });
            const double p95 = quantile(
                column(s, [&](const Sample& x) { return deg(x.n.free_arm_from_vertical_max_rad); }),
                0.95);
            return Figure{cat(pct(f), " (p95 max angle ", fixed(p95, 1), " deg)"), f, f >= 1.0};
        });
    add(cat("no locked knee (min flexion >= ", kLockedKneeDeg, " deg), share"), "100 %",
        [&](const auto& s) {
            if (none(s)) return Figure{};
            const double f = fraction(s, [](const Sample& x) {
                return x.n.knee_flexion_min_rad >= deg_to_rad(kLockedKneeDeg);
            });
            const double exact =
                fraction(s, [](const Sample& x) { return x.n.knee_flexion_min_rad == 0; });
            return Figure{cat(pct(f), " (exactly 0: ", pct(exact), ")"), f, f >= 1.0};
        });
    add("knee flexion grows with lower goals: Spearman(goal height, end knee)",
        cat("<= ", kKneeGoalSpearman), [&](const auto& s) {
            if (none(s)) return Figure{};
            const double r =
                spearman(column(s, [](const Sample& x) { return x.goal_height_h; }),
                         column(s, [](const Sample& x) { return x.n.knee_flexion_end_rad; }));
            const std::vector<double> t = knee_by_goal_tercile(s);
            return Figure{cat(fixed(r, 2), " (terciles low/mid/high ", fixed(t[0], 1), "/",
                              fixed(t[1], 1), "/", fixed(t[2], 1), " deg)"),
                          r, r <= kKneeGoalSpearman};
        });
    add("last-frame palm speed, m/s (p95 / max)", cat("max <= ", kEndSpeedMps), [&](const auto& s) {
        if (none(s)) return Figure{};
        const auto v = column(s, [](const Sample& x) { return x.n.end_palm_speed_mps; });
        const double mx = quantile(v, 1.0);
        return Figure{fixed(quantile(v, 0.95), 4) + " / " + fixed(mx, 4), mx, mx <= kEndSpeedMps};
    });
    add("end drift over the last 0.1 s, mm (p95 / max)", cat("max <= ", 1000 * kEndDriftM),
        [&](const auto& s) {
            if (none(s)) return Figure{};
            const auto v = column(s, [](const Sample& x) { return 1000 * x.n.end_drift_m; });
            const double mx = quantile(v, 1.0);
            return Figure{fixed(quantile(v, 0.95), 3) + " / " + fixed(mx, 3), mx,
                          mx <= 1000 * kEndDriftM};
        });
    const double gt_knee_step_p95 =
        quantile(column(gt, [&](const Sample& x) { return deg(x.n.knee_first_step_rad); }), 0.95);
    add("first-frame knee change, deg (p95 / max)",
        cat("synth p95 <= truth p95 (", fixed(gt_knee_step_p95, 2), ")"), [&](const auto& s) {
            if (none(s)) return Figure{};
            const auto v = column(s, [&](const Sample& x) { return deg(x.n.knee_first_step_rad); });
            const double p95 = quantile(v, 0.95);
            std::optional<bool> pass;
            // Float storage of the pose vectors alone moves a knee by ~1e-4 deg.
            constexpr double kFloatStorageDeg = 0.01;
            if (&s == &syn) pass = p95 <= gt_knee_step_p95 + kFloatStorageDeg;
            return Figure{fixed(p95, 2) + " / " + fixed(quantile(v, 1.0), 2), p95, pass};
        });
    // Guarantees that must still hold.
    const auto bound = [&](std::string criterion, double target, bool at_most, double scale,
                           int digits, auto get) {
        add(std::move(criterion), cat(at_most ? "max <= " : "min >= ", target),
            [&, at_most, target, scale, digits](const auto& s) {
                if (none(s)) return Figure{};
                const auto v = column(s, [&](const Sample& x) { return scale * get(x); });
                const double worst = quantile(v, at_most ? 1.0 : 0.0);
                return Figure{cat(fixed(quantile(v, 0.5), digits), " median, ",
                                  fixed(worst, digits), at_most ? " max" : " min"),
                              worst, at_most ? worst <= target : worst >= target};
            });
    };
    bound("guarantee: hand position error, mm", 1000 * kHandErrorM, true, 1000, 3,
          [](const Sample& x) { return x.q.hand_position_error_m; });
    bound("guarantee: hand rotation error, deg", kHandRotationDeg, true, 1, 3,
          [&](const Sample& x) { return deg(x.q.hand_rotation_error_rad); });
    bound("guarantee: self-collision clearance, mm", 1000 * kClearanceM, false, 1000, 2,
          [](const Sample& x) { return x.q.min_clearance_m; });
    bound("guarantee: foot slide, mm", 1000 * kFootSlideM, true, 1000, 4,
          [](const Sample& x) { return x.q.max_foot_slide_m; });
    bound("guarantee: joint-limit violation, deg", kLimitDeg, true, 1, 4,
          [&](const Sample& x) { return deg(x.q.limit_violation_rad); });
    bound("guarantee: speed vs minimum-jerk bell, % of peak", 100 * kSpeedDeviation, true, 100, 2,
          [](const Sample& x) { return x.speed_deviation; });
    add("guarantee: palm path straightness (median / p99)", cat("median <= ", kStraightnessMedian),
        [&](const auto& s) {
            if (none(s)) return Figure{};
            const auto v = column(s, [](const Sample& x) { return x.q.path_straightness; });
            const double med = quantile(v, 0.5);
            return Figure{fixed(med, 4) + " / " + fixed(quantile(v, 0.99), 4), med,
                          med <= kStraightnessMedian};
        });
    // Reference figures (not judged): what the motions look like in time.
    add("reference: duration, s (min / median / max)", "", [&](const auto& s) {
        if (none(s)) return Figure{};
        const auto v = column(s, [](const Sample& x) { return x.n.duration_s; });
        return Figure{fixed(quantile(v, 0), 2) + " / " + fixed(quantile(v, 0.5), 2) + " / " +
                          fixed(quantile(v, 1), 2),
                      quantile(v, 0.5),
                      {}};
    });
    add("reference: measured peak palm speed, m/s (median / max)", "", [&](const auto& s) {
        if (none(s)) return Figure{};
        const auto v = column(s, [](const Sample& x) { return x.n.peak_palm_speed_mps; });
        return Figure{
            fixed(quantile(v, 0.5), 2) + " / " + fixed(quantile(v, 1), 2), quantile(v, 0.5), {}};
    });
    return rows;
}

Sample sample_of(const ReachBody& body, const Motion& m) {
    Sample s;
    auto n = measure_naturalness(body.skeleton, m);
    if (!n) die(n.error().message);
    s.n = *n;
    s.q = m.metrics;
    // palm_trajectory_ws follows the right palm: a left-hand reach's is its mirror's.
    const auto palm =
        palm_trajectory_ws(body.skeleton, m.hand == Hand::kLeft ? mirror_motion(m) : m);
    if (!palm) die(palm.error().message);
    // The palm's travel as the timing rule places it in the clip (gaze lead,
    // minimum jerk no faster than Fitts's law, settle), for its path length.
    double length_m = 0;
    for (std::size_t i = 1; i < palm->size(); ++i) length_m += ((*palm)[i] - (*palm)[i - 1]).norm();
    const GenerateOptions g;
    const ReachTiming t =
        plan_reach_timing(length_m, m.params.velocity_mps, g.body_language.gaze_lead_s, g.timing);
    s.speed_deviation =
        measure_speed_profile(*palm, m.fps, t.lead_s, t.hand_s, t.peak_speed_mps(length_m))
            .max_deviation_fraction;
    s.goal_height_h = m.params.goal_ws.y() / m.params.height_m;
    return s;
}
}  // namespace

int main(int argc, char** argv) {
    std::uint64_t count = 2000, seed = 1;
    int threads = 1;
    HandChoice hands = HandChoice::kRight;
    const char* model_path = nullptr;
    const char* json_path = nullptr;
    bool post_process = true;
    for (int i = 1; i < argc; ++i) {
        const auto arg = [&](const char* name) {
            return !std::strcmp(argv[i], name) && i + 1 < argc;
        };
        if (arg("--count"))
            count = std::strtoull(argv[++i], nullptr, 10);
        else if (arg("--seed"))
            seed = std::strtoull(argv[++i], nullptr, 10);
        else if (arg("--threads"))
            threads = std::atoi(argv[++i]);
        else if (arg("--model"))
            model_path = argv[++i];
        else if (!std::strcmp(argv[i], "--no-ik"))
            post_process = false;
        else if (arg("--json"))
            json_path = argv[++i];
        else if (arg("--hand")) {
            const auto h = parse_hand_choice(argv[++i]);
            if (!h) die(cat("hand ", argv[i], " is unknown: valid are right, left, both"));
            hands = *h;
        } else
            die(cat("unknown argument ", argv[i]));
    }
    if (count == 0) die("--count 0: give at least 1 motion");
    if (threads < 1) die(cat("--threads ", threads, ": give 1 or more"));
    omp_set_num_threads(threads);
    Eigen::setNbThreads(threads);
    std::optional<nn::NetworkChain> chain;
    if (model_path) {
        auto c = load_model(model_path);
        if (!c) die(c.error().message);
        chain = std::move(*c);
    }
    nn::SynthesisParams synthesis;
    synthesis.corrector = nn::make_ik_corrector();
    synthesis.post_process = post_process;

    std::vector<Sample> gt, syn;
    std::uint64_t accepted = 0, synth_failed = 0;
    std::map<double, std::unique_ptr<ReachBody>> bodies;
    const auto body_of = [&](double height_m) -> const ReachBody& {
        auto& b = bodies[height_m];
        if (!b) b = std::make_unique<ReachBody>(*make_reach_body(height_m));
        return *b;
    };
    const std::clock_t c0 = std::clock();
    for (std::uint64_t first = 0; first < count; first += kChunk) {
        BatchOptions o;
        o.seed = seed;
        o.first_index = first;
        o.count = std::min(kChunk, count - first);
        o.threads = threads;
        o.sampling.hands = hands;
        auto items = generate_batch(o);
        if (!items) die(items.error().message);
        std::vector<ReachParams> requests;  // right-hand twins' requests
        for (const BatchItem& it : *items) {
            if (!it.outcome.accepted()) continue;
            ++accepted;
            const Motion& m = it.outcome.motion();
            gt.push_back(sample_of(body_of(m.params.height_m), m));
            // The chain makes right-hand reaches; a left-hand one's twin is
            // the mirrored request's, measured as naturalness measures the
            // left (in the mirror).
            requests.push_back(it.hand == Hand::kLeft ? mirror_params(it.params) : it.params);
        }
        if (!chain) continue;
        auto out = nn::synthesize_measured(*chain, requests, synthesis);
        if (!out) die(out.error().message);
        for (const nn::MeasuredMotion& mm : *out) {
            if (!mm.motion) {
                ++synth_failed;
                continue;
            }
            syn.push_back(sample_of(body_of(mm.motion->params.height_m), *mm.motion));
        }
    }
    const double cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;

    std::printf("naturalness_bench: %llu indices, seed %llu, hands %s, threads %d: %llu accepted",
                static_cast<unsigned long long>(count), static_cast<unsigned long long>(seed),
                std::string(hand_choice_name(hands)).c_str(), threads,
                static_cast<unsigned long long>(accepted));
    if (chain)
        std::printf(", %zu synthesized (%llu failed) with %s%s", syn.size(),
                    static_cast<unsigned long long>(synth_failed), model_path,
                    post_process ? "" : " without post-processing");
    std::printf("; %.1f CPU-s\n\n", cpu_s);
    const std::vector<Row> rows = criteria_rows(gt, syn);
    std::printf("%-74s | %-27s | %-46s | %-4s | %-46s | %-4s\n", "criterion", "target",
                "ground truth", "", "synthesized", "");
    for (const Row& r : rows)
        std::printf("%-74s | %-27s | %-46s | %-4s | %-46s | %-4s\n", r.criterion.c_str(),
                    r.target.c_str(), r.truth.text.c_str(), pass_text(r.truth.pass).c_str(),
                    r.synth.text.c_str(), pass_text(r.synth.pass).c_str());
    if (json_path) {
        std::string j =
            cat("{\n  \"count\": ", count, ",\n  \"seed\": ", seed,
                ",\n  \"hands\": ", json_string(std::string(hand_choice_name(hands))),
                ",\n  \"accepted\": ", accepted, ",\n  \"synthesized\": ", syn.size(),
                ",\n  \"model\": ", model_path ? json_string(model_path) : "null",
                ",\n  \"post_processed\": ", post_process ? "true" : "false", ",\n  \"rows\": [\n");
        for (std::size_t i = 0; i < rows.size(); ++i)
            j += cat("    {\"criterion\": ", json_string(rows[i].criterion),
                     ", \"target\": ", json_string(rows[i].target),
                     ", \"ground_truth\": ", json_figure(rows[i].truth),
                     ", \"synthesized\": ", json_figure(rows[i].synth), "}",
                     i + 1 < rows.size() ? ",\n" : "\n");
        j += "  ]\n}\n";
        if (const Status s = write_file_atomic(json_path, j); !s) die(s.error().message);
    }
    return 0;
}
