#include "core/nn/block_product.hpp"

namespace reachdb::nn {

namespace {
// Columns (or rows) of the result per block: a 128-row batch times 128 of
// 800 columns is 13 MFLOP, large enough for Eigen's kernel to run near its
// peak and small enough that a thread slowed by another process holds up
// the others for one block at most.
constexpr long kBlock = 128;
}  // namespace

void block_product(const MatrixRM& a, const MatrixRM& b, Transpose t, MatrixRM& c,
                   const RowVector* bias) {
    const long rows = t == Transpose::kA ? a.cols() : a.rows();
    const long cols = t == Transpose::kB ? b.rows() : b.cols();
    c.resize(rows, cols);
    // Split the longer side of c: a 800 x 91 gradient by rows, a batch by columns.
    const bool by_cols = cols >= rows;
    const long blocks = ((by_cols ? cols : rows) + kBlock - 1) / kBlock;
#pragma omp parallel for schedule(dynamic, 1) if (blocks > 1)
    for (long k = 0; k < blocks; ++k) {
        const long at = k * kBlock, n = std::min(kBlock, (by_cols ? cols : rows) - at);
        const long r0 = by_cols ? 0 : at, h = by_cols ? rows : n;
        const long c0 = by_cols ? at : 0, w = by_cols ? n : cols;
        auto out = c.block(r0, c0, h, w);
        if (t == Transpose::kNone) out.noalias() = a.middleRows(r0, h) * b.middleCols(c0, w);
        if (t == Transpose::kA)
            out.noalias() = a.middleCols(r0, h).transpose() * b.middleCols(c0, w);
        if (t == Transpose::kB)
            out.noalias() = a.middleRows(r0, h) * b.middleRows(c0, w).transpose();
        if (bias) out.rowwise() += bias->segment(c0, w);
    }
}

}  // namespace reachdb::nn
