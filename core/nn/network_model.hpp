#pragma once
// One trained network as it is stored: the Mlp and the normalisation of its
// inputs and outputs (paper, section 2.3). Predictions are in raw units.
#include "core/nn/mlp.hpp"
#include "core/nn/normalizer.hpp"

namespace reachdb::nn {

struct NetworkModel {
    Mlp mlp;
    Normalizer input_norm;   // over the raw inputs (#inputs)
    Normalizer output_norm;  // over the raw targets (#outputs)
};

// Raw outputs of raw inputs (#samples by #inputs), inference mode.
void predict(const NetworkModel& model, const MatrixRM& inputs, MatrixRM& outputs);

// Use `threads` threads for Eigen's products and reachdb's OpenMP loops;
// 0 keeps the OpenMP default (OMP_NUM_THREADS or all cores). Process-wide.
void set_thread_count(int threads);
int thread_count();

// Sets the thread count for its lifetime and restores the previous one.
class ThreadScope {
public:
    explicit ThreadScope(int threads);
    ~ThreadScope();
    ThreadScope(const ThreadScope&) = delete;
    ThreadScope& operator=(const ThreadScope&) = delete;

private:
    int eigen_threads_, omp_threads_;
};

}  // namespace reachdb::nn
