#include "core/nn/network_model.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace reachdb::nn {

void predict(const NetworkModel& model, const MatrixRM& inputs, MatrixRM& outputs) {
    MatrixRM x = inputs;
    model.input_norm.normalize(x);
    mlp_forward(model.mlp, x, outputs);
    model.output_norm.denormalize(outputs);
}

void set_thread_count(int threads) {
    if (threads <= 0) return;
#ifdef _OPENMP
    omp_set_num_threads(threads);
#endif
    Eigen::setNbThreads(threads);
}

int thread_count() { return Eigen::nbThreads(); }

ThreadScope::ThreadScope(int threads) : eigen_threads_(Eigen::nbThreads()), omp_threads_(1) {
#ifdef _OPENMP
    omp_threads_ = omp_get_max_threads();
#endif
    set_thread_count(threads);
}

ThreadScope::~ThreadScope() {
#ifdef _OPENMP
    omp_set_num_threads(omp_threads_);
#endif
    Eigen::setNbThreads(eigen_threads_);
}

}  // namespace reachdb::nn
