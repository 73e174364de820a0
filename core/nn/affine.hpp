#pragma once
// z = x W + b for inference, one row at a time in the same operations: every
// output is bias + x(r, 0) W(0, c) + x(r, 1) W(1, c) + ... in that order, so a
// row's bits do not depend on the other rows, their count, the chunking, the
// thread count or whether W is held as float16 (docs/sweep.md,
// "Determinism"). W is read unpacked from its row-major storage: streamed in
// storage order for a few rows (a single motion: one pass over the weights),
// in register tiles kept in L2 for many, where Eigen's GEMM first copies
// ("packs") all of W (docs/network.md, "Inference: where one motion's time
// goes").
#include "core/nn/mlp.hpp"

namespace reachdb::nn {

// x is #rows by w.rows(), w #inputs by #outputs, bias 1 by #outputs; z becomes
// #rows by #outputs. Runs on the calling thread.
void affine_rows(const MatrixRM& x, const MatrixRM& w, const RowVector& bias, MatrixRM& z);
// The same on float16 weights, widened as they are read: the same bits as on
// their float32 copy (fast where kFloat16Products, one by one elsewhere).
void affine_rows(const MatrixRM& x, const HalfMatrixRM& w, const RowVector& bias, MatrixRM& z);

}  // namespace reachdb::nn
