#pragma once
// The training products split into fixed blocks of the result, each block
// one single-threaded Eigen product, the blocks shared by however many
// threads run. The split depends on the shapes only, so every block, and so
// every weight, is the same to the bit on 1 thread or 16 and with any load:
// the thread count can change from one batch to the next (ThreadChooser)
// without changing what training computes. Eigen's own parallel product
// splits by the thread count and rounds differently with each.
#include "core/nn/mlp.hpp"

namespace reachdb::nn {

// c = a b (or a^T b, a b^T), with c resized; then c += bias row when given.
// Runs on the OpenMP threads of the caller's omp_set_num_threads; Eigen must
// be on one thread (ThreadScope(1)) so that each block stays one product.
enum class Transpose { kNone, kA, kB };
void block_product(const MatrixRM& a, const MatrixRM& b, Transpose t, MatrixRM& c,
                   const RowVector* bias = nullptr);

}  // namespace reachdb::nn
