#include "core/nn/affine.hpp"

#include <algorithm>
#include <type_traits>

#if defined(__F16C__) || defined(EIGEN_VECTORIZE_AVX512)
#include <immintrin.h>
#endif

namespace reachdb::nn {

namespace {
using Eigen::internal::pload;
using Eigen::internal::pload1;
using Eigen::internal::ploadu;
using Eigen::internal::pmadd;
using Eigen::internal::pset1;
using Eigen::internal::pstore;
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
// Fewer rows than kStreamMaxRows stream W instead (stream_rows): groups of
// up to kStreamGroup rows, kStreamDepth rows of W per pass over their sums
// (4 x 4 broadcasts + 4 sums + 1 W packet in 32 registers; 2 x 4 in 16).
// The chain's 30 layers with AVX-512 at load 4, tiles / stream time
// (docs/RESULTS.md): float16 2.5x at 1 row, 2.0 at 2-4, 1.1-1.2 at 8-12, 0.9
// at 24, about even at 16; float32 1.0-1.1x at 1 row, 0.7-1.0 from 2 on (4
// bytes a weight: the tiles' reuse from L2 beats the stream).
template <class W>
constexpr long kStreamMaxRows = std::is_same_v<W, float> ? 2
                                : kManyRegisters         ? 16
                                                         : kTileRows;
constexpr long kStreamGroup = kManyRegisters ? 4 : 2;
constexpr long kStreamDepth = 4;
// The stream asks for W this many rows ahead: the hardware prefetcher alone
// left a single motion's products 20-25 % slower while another process
// shared the L3 (one thread, the chain's 30 layers, docs/RESULTS.md).
constexpr long kPrefetchRows = 2 * kStreamDepth;

// kLanes weights from p as floats. Widening a float16 is exact, so a product
// on float16 weights is the same bits as on their float32 copy.
Packet load_weights(const float* p) { return ploadu<Packet>(p); }
Packet load_weights(const Eigen::half* p) {
#if defined(EIGEN_VECTORIZE_AVX512)
    return _mm512_cvtph_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
#elif defined(__F16C__) && defined(EIGEN_VECTORIZE_AVX)
    return _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
#else  // portable: one at a time (this build holds float32 weights, network_chain.hpp)
    alignas(64) float f[kLanes];
    for (long i = 0; i < kLanes; ++i) f[i] = float(p[i]);
    return pload<Packet>(f);
#endif
}

// The first n < kLanes values from p, the other lanes zero (a zero weight
// adds x * 0 = 0 to a lane nobody stores), and their store.
template <class T>
Packet load_first_copied(const T* p, long n) {
    T t[kLanes];
    std::fill(std::copy(p, p + n, t), t + kLanes, T(0.0f));  // Eigen::half() is uninitialised
    return load_weights(t);
}
Packet load_first(const float* p, long n) {
#if defined(EIGEN_VECTORIZE_AVX512)
    return _mm512_maskz_loadu_ps(__mmask16((1u << n) - 1), p);
#else
    return load_first_copied(p, n);
#endif
}
Packet load_first(const Eigen::half* p, long n) {
#if defined(EIGEN_VECTORIZE_AVX512) && defined(__AVX512BW__) && defined(__AVX512VL__)
    return _mm512_cvtph_ps(_mm256_maskz_loadu_epi16(__mmask16((1u << n) - 1), p));
#else
    return load_first_copied(p, n);
#endif
}
void store_first(float* p, const Packet& v, long n) {
#if defined(EIGEN_VECTORIZE_AVX512)
    _mm512_mask_storeu_ps(p, __mmask16((1u << n) - 1), v);
#else
    alignas(64) float t[kLanes];
    pstore(t, v);
    std::copy(t, t + n, p);
#endif
}

template <class W>
struct Operands {
    const float* x;  // row-major, stride depth
    const W* w;      // row-major, stride outputs
    const float* bias;
    float* z;  // row-major, stride outputs
    long depth, outputs;
};

// Rows r0 .. r0 + Rows - 1, output columns c0 .. c0 + Packets * kLanes - 1.
template <long Rows, long Packets, class W>
void tile(const Operands<W>& o, long r0, long c0) {
    Packet acc[Rows][Packets];
    for (long p = 0; p < Packets; ++p) {
        const Packet b = ploadu<Packet>(o.bias + c0 + p * kLanes);
        for (long r = 0; r < Rows; ++r) acc[r][p] = b;
    }
    const float* x = o.x + r0 * o.depth;
    const W* w = o.w + c0;
    for (long k = 0; k < o.depth; ++k, w += o.outputs) {
        Packet wp[Packets];
        for (long p = 0; p < Packets; ++p) wp[p] = load_weights(w + p * kLanes);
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
template <long Packets, class W>
void rows_of_tile(const Operands<W>& o, long rows, long c0) {
    long r = 0;
    for (; r + kTileRows <= rows; r += kTileRows) tile<kTileRows, Packets>(o, r, c0);
    if constexpr (kTileRows > 4)
        for (; r + 4 <= rows; r += 4) tile<4, Packets>(o, r, c0);
    for (; r < rows; ++r) tile<1, Packets>(o, r, c0);
}

// Many rows: column tiles outside, rows inside; a tile's slice of W (#inputs
// by 32 floats, 100 kB for 800 inputs with AVX-512) stays in L2 while every
// row uses it.
template <class W>
void tiled_rows(const Operands<W>& o, long rows) {
    long c = 0;
    for (; c + kTilePackets * kLanes <= o.outputs; c += kTilePackets * kLanes)
        rows_of_tile<kTilePackets>(o, rows, c);
    for (; c + kLanes <= o.outputs; c += kLanes) rows_of_tile<1>(o, rows, c);
    if (c == o.outputs) return;
    // The last columns (91 = 5 x 16 + 11) as one packet padded with zero
    // weights: the same operations as a whole packet, on a float32 copy of
    // W's columns.
    const long tail = o.outputs - c;
    MatrixRM w_tail = MatrixRM::Zero(o.depth, kLanes), z_tail(rows, kLanes);
    RowVector b_tail = RowVector::Zero(kLanes);
    for (long k = 0; k < o.depth; ++k)
        for (long i = 0; i < tail; ++i) w_tail(k, i) = float(o.w[k * o.outputs + c + i]);
    std::copy(o.bias + c, o.bias + o.outputs, b_tail.data());
    rows_of_tile<1>(
        Operands<float>{o.x, w_tail.data(), b_tail.data(), z_tail.data(), o.depth, kLanes}, rows,
        0);
    for (long r = 0; r < rows; ++r)
        std::copy(&z_tail(r, 0), &z_tail(r, 0) + tail, o.z + r * o.outputs + c);
}

// Rows r0 .. r0 + Rows - 1, rows k0 .. k0 + Depth - 1 of W added to their
// sums in z, each output in order k0, k0 + 1, ...
template <long Rows, long Depth, class W>
void stream_block(const Operands<W>& o, long r0, long k0) {
    Packet xk[Rows][Depth];
    for (long r = 0; r < Rows; ++r)
        for (long d = 0; d < Depth; ++d) xk[r][d] = pset1<Packet>(o.x[(r0 + r) * o.depth + k0 + d]);
    const W* w = o.w + k0 * o.outputs;
    float* z = o.z + r0 * o.outputs;
    const bool ahead = k0 + Depth + kPrefetchRows <= o.depth;  // rows to prefetch exist
    const auto add = [&](long c, auto load_w, auto load_z, auto store_z) {
        Packet acc[Rows];
        for (long r = 0; r < Rows; ++r) acc[r] = load_z(z + r * o.outputs + c);
        for (long d = 0; d < Depth; ++d) {
            const Packet wp = load_w(w + d * o.outputs + c);
            for (long r = 0; r < Rows; ++r) acc[r] = pmadd(xk[r][d], wp, acc[r]);
        }
        for (long r = 0; r < Rows; ++r) store_z(z + r * o.outputs + c, acc[r]);
    };
    long c = 0;
    for (; c + kLanes <= o.outputs; c += kLanes)
        add(
            c,
            [&](const W* p) {
                if (ahead) Eigen::internal::prefetch(p + kPrefetchRows * o.outputs);
                return load_weights(p);
            },
            [](const float* p) { return ploadu<Packet>(p); },
            [](float* p, const Packet& v) { pstoreu(p, v); });
    if (const long n = o.outputs - c; n > 0)
        add(
            c, [n](const W* p) { return load_first(p, n); },
            [n](const float* p) { return load_first(p, n); },
            [n](float* p, const Packet& v) { store_first(p, v, n); });
}

// Few rows (a single motion is one): W read once per group of rows, row by
// row and so in storage order, asked for kPrefetchRows ahead; the sums wait
// in z (L1) between blocks of rows of W. Each output is still bias
// + x0 W0c + x1 W1c + ..., the same operations as tile.
template <long Rows, class W>
void stream_rows(const Operands<W>& o, long r0) {
    for (long r = 0; r < Rows; ++r)
        std::copy(o.bias, o.bias + o.outputs, o.z + (r0 + r) * o.outputs);
    long k = 0;
    for (; k + kStreamDepth <= o.depth; k += kStreamDepth)
        stream_block<Rows, kStreamDepth>(o, r0, k);
    for (; k < o.depth; ++k) stream_block<Rows, 1>(o, r0, k);
}

template <class W>
void affine(const MatrixRM& x, const W* w, long depth, long outputs, const RowVector& bias,
            MatrixRM& z) {
    assert(x.cols() == depth && bias.size() == outputs);
    const long rows = x.rows();
    z.resize(rows, outputs);
    const Operands<W> o{x.data(), w, bias.data(), z.data(), depth, outputs};
    if (rows >= kStreamMaxRows<W>) return tiled_rows(o, rows);
    long r = 0;
    for (; r + kStreamGroup <= rows; r += kStreamGroup) stream_rows<kStreamGroup>(o, r);
    if constexpr (kStreamGroup > 2)
        if (r + 2 <= rows) stream_rows<2>(o, r), r += 2;
    if (r < rows) stream_rows<1>(o, r);
}
}  // namespace

void affine_rows(const MatrixRM& x, const MatrixRM& w, const RowVector& bias, MatrixRM& z) {
    affine(x, w.data(), w.rows(), w.cols(), bias, z);
}

void affine_rows(const MatrixRM& x, const HalfMatrixRM& w, const RowVector& bias, MatrixRM& z) {
    affine(x, w.data(), w.rows(), w.cols(), bias, z);
}

}  // namespace reachdb::nn
