// Training's automatic thread count against one thread and every core, with
// and without another CPU-bound process (a busy loop this program forks) on
// the machine. One run, so the ratios compare like with like; the weights are
// the same on every count (checked here too), so only the speed differs.
// Each count runs --rounds times, the counts in turn, and its median rate
// counts: the machine's own speed drifts by ±10 % over a minute, more than
// the differences measured.
// Usage: threads_bench [--samples N] [--epochs E] [--rounds R]
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/nn/random.hpp"
#include "core/nn/trainer.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace reachdb;
using namespace reachdb::nn;

namespace {

MatrixRM random_matrix(long rows, long cols, std::uint64_t seed) {
    MatrixRM m(rows, cols);
    Rng rng(seed);
    for (long i = 0; i < m.size(); ++i) m.data()[i] = float(rng.uniform() - 0.5);
    return m;
}

// A child process spinning on the CPU until killed: "another program on one core".
pid_t start_competitor() {
    const pid_t pid = fork();
    if (pid == 0) {
        volatile unsigned long x = 0;
        for (;;) x = x + 1;
    }
    return pid;
}

void stop(pid_t pid) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
}

struct Run {
    double samples_per_s = 0;
    Mlp weights;
};

Run train_for(int threads, long samples, int epochs) {
    TrainParams p;
    p.optimizer.kind = OptimizerKind::kAdam;
    p.optimizer.learning_rate = 1e-3;
    p.epochs = epochs;
    p.patience = 0;
    p.threads = threads;
    const SupervisedSet train{random_matrix(samples, 100, 31), random_matrix(samples, 91, 32)};
    const SupervisedSet validation{random_matrix(64, 100, 33), random_matrix(64, 91, 34)};
    TrainerState state = *start_training(train, p, 7);
    NetworkTrainer trainer(train, validation, p, 7, state);
    const auto t0 = std::chrono::steady_clock::now();
    while (!state.finished) trainer.run_epoch();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return {double(samples) * epochs / s, state.model.mlp};
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

bool same(const Mlp& a, const Mlp& b) {
    for (std::size_t l = 0; l < a.layers.size(); ++l)
        if (a.layers[l].weights != b.layers[l].weights || a.layers[l].bias != b.layers[l].bias)
            return false;
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    long samples = 32000;
    int epochs = 3, rounds = 3;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--samples")) samples = std::atol(argv[i + 1]);
        if (!std::strcmp(argv[i], "--epochs")) epochs = std::atoi(argv[i + 1]);
        if (!std::strcmp(argv[i], "--rounds")) rounds = std::max(1, std::atoi(argv[i + 1]));
    }
    int cores = 1;
#ifdef _OPENMP
    cores = omp_get_num_procs();
#endif
    std::printf(
        "training 100-800-600-91, batch 128, %ld samples x %d epochs, %d cores, median of %d "
        "rounds\n",
        samples, epochs, cores, rounds);
    std::printf("%-28s %14s %14s %14s %10s %10s\n", "", "1 thread", "all cores", "automatic",
                "auto / 1", "auto / all");
    Mlp reference;
    bool all_same = true;
    for (bool compete : {false, true}) {
        const pid_t other = compete ? start_competitor() : 0;
        std::array<std::vector<double>, 3> rates;  // one thread, all cores, automatic
        for (int r = 0; r < rounds; ++r)
            for (std::size_t c = 0; c < rates.size(); ++c) {
                const Run run = train_for(c == 0 ? 1 : c == 1 ? cores : 0, samples, epochs);
                if (reference.layers.empty()) reference = run.weights;
                all_same = all_same && same(run.weights, reference);
                rates[c].push_back(run.samples_per_s);
            }
        if (compete) stop(other);
        const double one = median(rates[0]), all = median(rates[1]), automatic = median(rates[2]);
        std::printf("%-28s %10.0f s/s %10.0f s/s %10.0f s/s %9.2fx %9.2fx\n",
                    compete ? "with a busy loop beside" : "alone (as the machine is)", one, all,
                    automatic, automatic / one, automatic / all);
    }
    std::printf("weights the same on every count and load: %s\n", all_same ? "yes" : "NO");
    return all_same ? 0 : 1;
}
