// Synthesis throughput of the network chain, in one run (docs/sweep.md):
//   1. keyframes only: the chained evaluation of a batch (10 products);
//   2. full synthesis at 30 fps dense frames, without and with the IK
//      post-processing, each also with every quality metric measured
//      (nn::synthesize_measured, what a sweep stores);
//   3. written to a library: measured motions inserted in transactions of
//      --batch (what `reachdb sweep` does, without its pipelining);
//   4. single-motion latency;
//   5. the ground-truth generator on the same requests, per motion.
// The chain is the paper's 100-800-600-91 network, trained (Adam) on the
// generator's ground truth: --train-indices generator indices (3,000, about
// 2,800 accepted motions) for --train-epochs (4). The chain's speed does not
// depend on the weights, but the post-processing's does: a poorly trained
// chain makes longer, wobblier motions with more frames out of range and in
// collision (one epoch on 559 motions: 51 frames per motion against the
// ground truth's 32, and nearly twice the post-processing per frame). The generator
// stage prints the ground truth's frames per motion for comparison;
// --model loads a trained chain instead (docs/sweep.md).
//   synth_bench [--quick] [--motions N] [--threads T] [--save-model FILE] [--model FILE]
//               [--train-indices N] [--train-epochs E] [--chain-only] [--single-only]
// --save-model keeps the trained chain, e.g. to time `reachdb sweep` with it;
// --chain-only stops after the keyframes stage (for profiling the products);
// --single-only runs the three single-motion figures alone (for profiling them).
#include <omp.h>
#include <unistd.h>

#include <Eigen/Core>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "bench/process_cpu.hpp"
#include "core/generate/batch.hpp"
#include "core/nn/chain_trainer.hpp"
#include "core/nn/ik_correction.hpp"
#include "core/nn/measured_synthesis.hpp"
#include "core/postures.hpp"
#include "db/library.hpp"
#include "db/model_registry.hpp"
#include "db/motion_store.hpp"
#include "exporters/model_file.hpp"

using namespace reachdb;
using namespace reachdb::nn;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

void die(const std::string& m) {
    std::fprintf(stderr, "synth_bench: %s\n", m.c_str());
    std::exit(2);
}

template <typename T>
T must(Result<T> r) {
    if (!r) die(r.error().message);
    return std::move(*r);
}

double mean_frames(const std::vector<MeasuredMotion>& ms) {
    double f = 0, n = 0;
    for (const auto& m : ms)
        if (m.motion) f += double(m.motion->frames.size()), n += 1;
    return n > 0 ? f / n : 0;
}

int failures(const std::vector<MeasuredMotion>& ms) {
    int n = 0;
    for (const auto& m : ms) n += m.motion ? 0 : 1;
    return n;
}

// The chain with every weight held as float32 (a float16 chain widened).
NetworkChain widened(NetworkChain chain) {
    for (NetworkModel& m : chain.networks)
        for (Layer& l : m.mlp.layers) l.weights = l.float_weights(), l.halves = {};
    return chain;
}

// The limit of a single motion: one pass over `bytes` of memory, as a plain
// sum (8 accumulators, so the adds keep up with the loads), in ms, the mean
// of `passes` back to back (the cache as the single motions leave it).
double sum_pass_ms(long bytes, int passes) {
    using Packet = Eigen::internal::packet_traits<float>::type;
    constexpr long kLanes = Eigen::internal::packet_traits<float>::size, kSums = 8;
    const long n = bytes / 4 / (kLanes * kSums) * (kLanes * kSums);
    const Eigen::ArrayXf data = Eigen::ArrayXf::LinSpaced(n, 0.0f, 1.0f);
    float total = 0;
    Clock::time_point t0;
    for (int pass = -1; pass < passes; ++pass) {  // pass -1 warms up
        if (pass == 0) t0 = Clock::now();
        Packet sums[kSums];
        for (Packet& p : sums) p = Eigen::internal::pset1<Packet>(0.0f);
        for (long i = 0; i < n; i += kLanes * kSums)
            for (long j = 0; j < kSums; ++j)
                sums[j] = Eigen::internal::padd(
                    sums[j], Eigen::internal::ploadu<Packet>(data.data() + i + j * kLanes));
        for (long j = 1; j < kSums; ++j) sums[0] = Eigen::internal::padd(sums[0], sums[j]);
        total += Eigen::internal::predux(sums[0]);
    }
    const double ms = seconds_since(t0) / passes * 1e3;
    if (!(total > 0)) die("the sum pass summed nothing");  // keeps the loop
    return ms;
}

long weight_count(const NetworkChain& chain) {
    long n = 0;
    for (const NetworkModel& m : chain.networks)
        for (const Layer& l : m.mlp.layers) n += l.inputs() * l.outputs();
    return n;
}

// 30 fps, with the IK post-processing or none.
SynthesisParams synthesis_params(bool ik) {
    SynthesisParams p;
    if (ik)
        p.corrector = make_ik_corrector();
    else
        p.post_process = false;
    return p;
}

// Mean ms (and CPU-ms) of one motion's keyframes, request i % #requests.
void single_keyframes(const NetworkChain& chain, const MatrixRM& starts, const MatrixRM& conditions,
                      int singles, const char* label) {
    MatrixRM one_kf;
    const auto t0 = Clock::now();
    const double c0 = bench::process_cpu_seconds();
    for (int i = 0; i < singles; ++i) {
        const long r = i % starts.rows();
        run_chain(chain, starts.middleRows(r, 1), conditions.middleRows(r, 1), one_kf);
    }
    std::printf("single motion, keyframes only%s: %.3f ms, %.3f CPU-ms\n", label,
                seconds_since(t0) / singles * 1e3,
                (bench::process_cpu_seconds() - c0) / singles * 1e3);
}

// What bounds a single motion: its keyframes on a float32 copy of a float16
// chain, few rows together (below 16 rows affine_rows streams float16
// weights, once per group of up to 4 rows; from 16 on it tiles), and one
// pass over the weights' bytes.
void single_motion_limits(const NetworkChain& chain, const MatrixRM& starts,
                          const MatrixRM& conditions, int singles) {
    const NetworkChain wide = widened(chain);
    if (chain.weights == WeightPrecision::kFloat16 && kFloat16Products) {
        single_keyframes(wide, starts, conditions, singles, ", float32 weights in memory");
        single_keyframes(chain, starts, conditions, singles, "");  // again, for the noise
    }
    for (const long rows : {1, 2, 4, 8, 11, 12, 16, 24}) {
        double ms[2];
        for (int f32 = 0; f32 < 2; ++f32) {
            MatrixRM kf;
            const auto t0 = Clock::now();
            const int repeats = std::max(1, singles / int(rows));
            for (int i = 0; i < repeats; ++i)
                run_chain(f32 ? wide : chain, starts.topRows(rows), conditions.topRows(rows), kf);
            ms[f32] = seconds_since(t0) / repeats / double(rows) * 1e3;
        }
        std::printf("keyframes only, %ld rows together: %.3f ms per row, float32 copy %.3f\n", rows,
                    ms[0], ms[1]);
    }
    const long weights = weight_count(chain);
    std::printf(
        "one pass over the weights' bytes (a plain sum): float16 %.1f MB %.3f ms, float32 "
        "%.1f MB %.3f ms\n",
        weights * 2e-6, sum_pass_ms(weights * 2, singles), weights * 4e-6,
        sum_pass_ms(weights * 4, singles));
}

// 4. Single-motion latency (one thread's worth: a batch of one), and the
// chain's share of it: one row through the ten networks. Request i % #requests.
void single_motions(const NetworkChain& chain, std::span<const ReachParams> requests,
                    const MatrixRM& starts, const MatrixRM& conditions, int singles, bool limits) {
    single_keyframes(chain, starts, conditions, singles, "");
    if (limits) single_motion_limits(chain, starts, conditions, singles);
    const SynthesisParams plain = synthesis_params(false), with_ik = synthesis_params(true);
    for (bool ik : {false, true}) {
        const auto t0 = Clock::now();
        const double c0 = bench::process_cpu_seconds();
        for (int i = 0; i < singles; ++i)
            (void)synthesize(chain, requests.subspan(std::size_t(i) % requests.size(), 1),
                             ik ? with_ik : plain);
        std::printf("single motion, %s IK: %.2f ms, %.2f CPU-ms\n", ik ? "with" : "no",
                    seconds_since(t0) / singles * 1e3,
                    (bench::process_cpu_seconds() - c0) / singles * 1e3);
    }
}

}  // namespace

int main(int argc, char** argv) {
    bool quick = false;
    int motions_n = 4000, threads = 0, batch_n = 2000, train_indices = 3000, train_epochs = 4;
    const char* keep_model = nullptr;
    const char* load_path = nullptr;
    bool chain_only = false, single_only = false;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--quick"))
            quick = true;
        else if (!std::strcmp(argv[i], "--motions") && i + 1 < argc)
            motions_n = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
            threads = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--save-model") && i + 1 < argc)
            keep_model = argv[++i];
        else if (!std::strcmp(argv[i], "--model") && i + 1 < argc)
            load_path = argv[++i];
        else if (!std::strcmp(argv[i], "--train-indices") && i + 1 < argc)
            train_indices = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--train-epochs") && i + 1 < argc)
            train_epochs = std::atoi(argv[++i]);
        else if (!std::strcmp(argv[i], "--chain-only"))
            chain_only = true;
        else if (!std::strcmp(argv[i], "--single-only"))
            single_only = true;
        else
            die(std::string("unknown argument ") + argv[i]);
    }
    if (quick) motions_n = 500, batch_n = 250;
    if (threads > 0) omp_set_num_threads(threads), Eigen::setNbThreads(threads);
    std::printf("threads %d, load average at start: ", omp_get_max_threads());
    if (FILE* f = std::fopen("/proc/loadavg", "r")) {
        char buf[64] = {};
        if (std::fgets(buf, sizeof buf, f)) std::printf("%s", buf);
        std::fclose(f);
    }

    // Ground truth for training: the generator's motions of the paper's distribution.
    BatchOptions gen;
    gen.seed = 1;
    gen.count = load_path ? 0
                : quick   ? 150
                          : std::uint64_t(train_indices);  // a loaded chain needs no training data
    auto t0 = Clock::now();
    double c0 = bench::process_cpu_seconds();
    const auto gt = gen.count > 0 ? must(generate_batch(gen)) : std::vector<BatchItem>{};
    const double gt_batch_s = seconds_since(t0);
    std::vector<Motion> train_motions;
    for (const BatchItem& it : gt)
        if (it.outcome.accepted()) train_motions.push_back(it.outcome.motion());
    if (!gt.empty())
        std::printf("generator: %zu indices (%zu accepted) in %.2f s = %.2f ms per index\n",
                    gt.size(), train_motions.size(), gt_batch_s,
                    gt_batch_s / double(gt.size()) * 1e3);
    const NetworkChain chain = load_path ? must(load_model(load_path)) : [&] {
        const ChainDataset data = must(make_chain_dataset(train_motions));
        TrainParams tp;  // the paper's 100-800-600-91
        tp.epochs = train_epochs;
        tp.optimizer.kind = OptimizerKind::kAdam;
        tp.optimizer.learning_rate = 1e-3;
        ChainTrainingState state = must(start_chain_training(data, tp, "synth_bench"));
        if (Status s = train_chain(data, state, {}); !s) die(s.error().message);
        return must(finish_chain(state));
    }();
    if (keep_model)
        if (Status s = save_model(keep_model, chain); !s) die(s.error().message);

    // Requests of the paper's distribution (another seed than the training data).
    std::vector<ReachParams> requests;
    for (int i = 0; i < motions_n; ++i) requests.push_back(sample_reach(2, std::uint64_t(i)));

    // 1. Keyframes only.
    MatrixRM starts(motions_n, kPoseDims), conditions(motions_n, kConditionDims), keyframes;
    for (int i = 0; i < motions_n; ++i) {
        const Skeleton sk = *make_skeleton(requests[std::size_t(i)].height_m);
        const PoseVector start = pack_pose(standing_pose(sk));
        for (int c = 0; c < kPoseDims; ++c) starts(i, c) = start[std::size_t(c)];
        conditions.row(i) = condition_row(requests[std::size_t(i)]);
    }
    if (single_only) {
        single_motions(chain, requests, starts, conditions, 2000, false);
        return 0;
    }
    run_chain(chain, starts, conditions, keyframes);  // warm-up
    t0 = Clock::now();
    c0 = bench::process_cpu_seconds();
    constexpr int kChainRepeats = 3;
    for (int r = 0; r < kChainRepeats; ++r) run_chain(chain, starts, conditions, keyframes);
    const double chain_s = seconds_since(t0) / kChainRepeats,
                 chain_cpu = (bench::process_cpu_seconds() - c0) / kChainRepeats;
    std::printf("keyframes only (chain, batch %d): %.0f motions/s, %.0f per CPU-s\n", motions_n,
                motions_n / chain_s, motions_n / chain_cpu);
    if (chain.weights == WeightPrecision::kFloat16 && kFloat16Products) {
        const NetworkChain wide = widened(chain);
        run_chain(wide, starts, conditions, keyframes);  // warm-up
        t0 = Clock::now();
        c0 = bench::process_cpu_seconds();
        for (int r = 0; r < kChainRepeats; ++r) run_chain(wide, starts, conditions, keyframes);
        std::printf(
            "keyframes only (chain, batch %d), float32 weights in memory: %.0f motions/s, %.0f per "
            "CPU-s\n",
            motions_n, motions_n * kChainRepeats / seconds_since(t0),
            motions_n * kChainRepeats / (bench::process_cpu_seconds() - c0));
    }
    if (chain_only) return 0;

    // 2. Full synthesis, 30 fps.
    const SynthesisParams plain = synthesis_params(false), with_ik = synthesis_params(true);
    t0 = Clock::now();
    c0 = bench::process_cpu_seconds();
    const auto raw = must(synthesize(chain, requests, plain));
    const double raw_s = seconds_since(t0), raw_cpu = bench::process_cpu_seconds() - c0;
    double frames = 0;
    for (const auto& m : raw) frames += double(m.motion.frames.size());
    std::printf("synthesis, 30 fps, no IK: %.0f motions/s, %.0f per CPU-s (%.1f frames/motion)\n",
                motions_n / raw_s, motions_n / raw_cpu, frames / motions_n);
    t0 = Clock::now();
    c0 = bench::process_cpu_seconds();
    const auto measured_plain = must(synthesize_measured(chain, requests, plain));
    const double mp_s = seconds_since(t0), mp_cpu = bench::process_cpu_seconds() - c0;
    std::printf("synthesis + metrics, no IK: %.0f motions/s, %.0f per CPU-s (%d failed)\n",
                motions_n / mp_s, motions_n / mp_cpu, failures(measured_plain));
    const int ik_n = quick ? motions_n : std::min(motions_n, 2000);
    const std::span<const ReachParams> ik_requests(requests.data(), std::size_t(ik_n));
    t0 = Clock::now();
    c0 = bench::process_cpu_seconds();
    const auto ik_raw = must(synthesize(chain, ik_requests, with_ik));
    const double ik_s = seconds_since(t0), ik_cpu = bench::process_cpu_seconds() - c0;
    std::printf("synthesis, 30 fps, with IK: %.0f motions/s, %.0f per CPU-s (%d motions)\n",
                ik_n / ik_s, ik_n / ik_cpu, ik_n);
    t0 = Clock::now();
    c0 = bench::process_cpu_seconds();
    const auto measured_ik = must(synthesize_measured(chain, ik_requests, with_ik));
    const double mi_s = seconds_since(t0), mi_cpu = bench::process_cpu_seconds() - c0;
    std::printf(
        "synthesis + metrics, with IK: %.0f motions/s, %.0f per CPU-s (%d failed, %.1f "
        "frames/motion)\n",
        ik_n / mi_s, ik_n / mi_cpu, failures(measured_ik), mean_frames(measured_ik));

    // 3. Into a library, as the sweep stores them.
    const std::string path = "/tmp/synth_bench_" + std::to_string(getpid()) + ".db";
    const std::string model_path = path + ".rdbn";
    if (Status s = save_model(model_path, chain); !s) die(s.error().message);
    for (bool ik : {false, true}) {
        std::filesystem::remove(path);
        db::Library lib = must(db::Library::open(path, {.access = db::Access::kCreate}));
        const int64_t model_id = must(db::register_model(lib, model_path, chain));
        const int n = ik ? ik_n : motions_n;
        int stored = 0;
        t0 = Clock::now();
        c0 = bench::process_cpu_seconds();
        for (int first = 0; first < n; first += batch_n) {
            const int count = std::min(batch_n, n - first);
            auto ms = must(synthesize_measured(
                chain, std::span(requests).subspan(std::size_t(first), std::size_t(count)),
                ik ? with_ik : plain));
            std::vector<db::MotionRecord> records;
            records.reserve(ms.size());
            for (auto& m : ms) {
                if (!m.motion) continue;
                db::MotionRecord r;
                r.motion = std::move(*m.motion);
                r.model_id = model_id;
                records.push_back(std::move(r));
            }
            stored += int(must(db::insert_motions(lib, records)).size());
        }
        const double s = seconds_since(t0), cpu = bench::process_cpu_seconds() - c0;
        std::printf(
            "written to a library (synthesis + metrics + insert, batches of %d), %s IK: %.0f "
            "motions/s, "
            "%.0f per CPU-s (%d stored)\n",
            batch_n, ik ? "with" : "no", n / s, n / cpu, stored);
    }
    std::filesystem::remove(path);
    std::filesystem::remove(path + "-wal");
    std::filesystem::remove(path + "-shm");
    std::filesystem::remove(model_path);

    single_motions(chain, requests, starts, conditions, quick ? 50 : 200, true);

    // 5. The ground-truth generator on the same requests, all threads.
    const int gt_n = quick ? 50 : 200;
    GenerateOptions go;
    t0 = Clock::now();
    c0 = bench::process_cpu_seconds();
    int accepted = 0;
    long gt_frames = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : accepted, gt_frames)
    for (int i = 0; i < gt_n; ++i) {
        auto o = generate_reach(requests[std::size_t(i)], go, std::uint64_t(i));
        if (o && o->accepted()) {
            ++accepted;
            gt_frames += long(o->motion().frames.size());
        }
    }
    const double gen_s = seconds_since(t0) / gt_n,
                 gen_cpu = (bench::process_cpu_seconds() - c0) / gt_n;
    const double syn_ik_s = mi_s / ik_n, syn_plain_s = mp_s / motions_n;
    std::printf(
        "ground-truth generator, same requests: %.2f ms/motion, %.2f CPU-ms/motion (%d of %d "
        "accepted, %.1f frames/motion); "
        "network with IK + metrics %.3f ms/motion (generator / network = %.2f), without IK "
        "%.3f ms (%.2f)\n",
        gen_s * 1e3, gen_cpu * 1e3, accepted, gt_n,
        accepted > 0 ? double(gt_frames) / accepted : 0.0, syn_ik_s * 1e3, gen_s / syn_ik_s,
        syn_plain_s * 1e3, gen_s / syn_plain_s);
    return 0;
}
