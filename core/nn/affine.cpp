#include "core/nn/affine.hpp"

namespace reachdb::nn {

namespace {
using Eigen::internal::pload1;
using Eigen::internal::ploadu;
using Eigen::internal::pmadd;
using Eigen::internal::pstoreu;
using Packet = Eigen::internal::packet_traits<float>::type;
constexpr long kLanes = Eigen::internal::packet_traits<float>::size;
// A register tile of kTileRows rows by kTilePackets packets of outputs: with
// AVX-512 (32 registers) 12 x 2 = 24 accumulators, 2 W packets and the
// broadcast input; with 16 registers (SSE, AVX) 3 x 4. Each W packet loaded
// serves every row of the tile. On 64 rows of the paper's layers, 12 x 2 ran
// at 0.9-2.2x Eigen's GEMM and 3 x 4 (SSE) at 0.7-1.1x (noisy, under load).
constexpr bool kManyRegisters = EIGEN_ARCH_DEFAULT_NUMBER_OF_REGISTERS >= 32;
constexpr long kTileRows = kManyRegisters ? 12 : 3;
constexpr long kTilePackets = kManyRegisters ? 2 : 4;

struct Operands {
    const float* x;  // row-major, stride depth
    const float* w;  // row-major, stride outputs
    const float* bias;
    float* z;  // row-major, stride outputs
    long depth, outputs;
};

// Rows r0 .. r0 + Rows - 1, output columns c0 .. c0 + Packets * kLanes - 1.
template <long Rows, long Packets>
void tile(const Operands& o, long r0, long c0) {
    Packet acc[Rows][Packets];
    for (long p = 0; p < Packets; ++p) {
        const Packet b = ploadu<Packet>(o.bias + c0 + p * kLanes);
        for (long r = 0; r < Rows; ++r) acc[r][p] = b;
    }
    const float* x = o.x + r0 * o.depth;
    const float* w = o.w + c0;
    for (long k = 0; k < o.depth; ++k, w += o.outputs) {
        Packet wp[Packets];
        for (long p = 0; p < Packets; ++p) wp[p] = ploadu<Packet>(w + p * kLanes);
        for (long r = 0; r < Rows; ++r) {
            const Packet xr = pload1<Packet>(x + r * o.depth + k);
            for (long p = 0; p < Packets; ++p) acc[r][p] = pmadd(xr, wp[p], acc[r][p]);
        }
    }
    for (long r = 0; r < Rows; ++r)
        for (long p = 0; p < Packets; ++p)
            pstoreu(o.z + (r0 + r) * o.outputs + c0 + p * kLanes, acc[r][p]);
}

// Every row through tiles of Packets packets at column c0: whole tiles of
// kTileRows rows, then 4, then single rows (the same operations per row).
template <long Packets>
void rows_of_tile(const Operands& o, long rows, long c0) {
    long r = 0;
    for (; r + kTileRows <= rows; r += kTileRows) tile<kTileRows, Packets>(o, r, c0);
    if constexpr (kTileRows > 4)
        for (; r + 4 <= rows; r += 4) tile<4, Packets>(o, r, c0);
    for (; r < rows; ++r) tile<1, Packets>(o, r, c0);
}
}  // namespace

void affine_rows(const MatrixRM& x, const MatrixRM& w, const RowVector& bias, MatrixRM& z) {
    assert(x.cols() == w.rows() && bias.size() == w.cols());
    const long rows = x.rows(), depth = w.rows(), outputs = w.cols();
    z.resize(rows, outputs);
    const Operands o{x.data(), w.data(), bias.data(), z.data(), depth, outputs};
    // Column tiles outside, rows inside: a tile's slice of W (#inputs by 32
    // floats, 100 kB for 800 inputs with AVX-512) stays in L2 while every row uses it.
    long c = 0;
    for (; c + kTilePackets * kLanes <= outputs; c += kTilePackets * kLanes)
        rows_of_tile<kTilePackets>(o, rows, c);
    for (; c + kLanes <= outputs; c += kLanes) rows_of_tile<1>(o, rows, c);
    if (c == outputs) return;
    // The last columns (91 = 5 x 16 + 11) as one packet padded with zero
    // weights: the same operations as a whole packet, on a copy of W's columns.
    const long tail = outputs - c;
    MatrixRM w_tail = MatrixRM::Zero(depth, kLanes), z_tail(rows, kLanes);
    RowVector b_tail = RowVector::Zero(kLanes);
    w_tail.leftCols(tail) = w.rightCols(tail);
    b_tail.head(tail) = bias.tail(tail);
    rows_of_tile<1>({x.data(), w_tail.data(), b_tail.data(), z_tail.data(), depth, kLanes}, rows,
                    0);
    z.rightCols(tail) = z_tail.leftCols(tail);
}

}  // namespace reachdb::nn
