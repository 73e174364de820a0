#include "core/nn/mlp.hpp"

#include <catch2/catch.hpp>

#include "core/nn/affine.hpp"
#include "core/nn/network_model.hpp"
#include "core/nn/random.hpp"
#include "core/nn/trainer.hpp"

using namespace reachdb::nn;

namespace {
MatrixRM random_matrix(long rows, long cols, std::uint64_t seed) {
    MatrixRM m(rows, cols);
    Rng rng(seed);
    for (long i = 0; i < m.size(); ++i) m.data()[i] = float(rng.normal());
    return m;
}

double loss_of(const Mlp& mlp, const MatrixRM& x, const MatrixRM& y, const DropoutParams& d) {
    MlpWorkspace ws;
    mlp_forward_train(mlp, x, d, ws);
    return mean_squared_error(ws.activations.back(), y);
}

// Central differences in float32: a step of 1e-2 keeps the rounding noise of
// the loss (~1e-7 relative) below 1e-4 of the gradient; the ELU curvature
// makes the truncation error ~h^2 |f'''| ~ 1e-4.
constexpr float kStep = 1e-2f;
constexpr double kAbsTolerance = 2e-3;
constexpr double kRelTolerance = 2e-2;

void check_gradients(const DropoutParams& dropout) {
    const int dims[] = {5, 7, 6, 3};
    Mlp mlp = *make_mlp(dims, WeightInit::kGlorotUniform, 3);
    for (Layer& l : mlp.layers) l.bias = random_matrix(1, l.bias.size(), 4) * 0.3f;
    const MatrixRM x = random_matrix(9, 5, 1), y = random_matrix(9, 3, 2);

    MlpWorkspace ws;
    mlp_forward_train(mlp, x, dropout, ws);
    const MatrixRM d_out = (ws.activations.back() - y) * (2.0f / float(y.size()));
    Mlp grads = mlp.zeros_like();
    mlp_backward(mlp, ws, d_out, grads);

    int checked = 0;
    for (std::size_t l = 0; l < mlp.layers.size(); ++l)
        for (int which = 0; which < 2; ++which) {
            float* p = which == 0 ? mlp.layers[l].weights.data() : mlp.layers[l].bias.data();
            const float* g =
                which == 0 ? grads.layers[l].weights.data() : grads.layers[l].bias.data();
            const long n = which == 0 ? mlp.layers[l].weights.size() : mlp.layers[l].bias.size();
            for (long i = 0; i < n; ++i) {
                const float saved = p[i];
                p[i] = saved + kStep;
                const double up = loss_of(mlp, x, y, dropout);
                p[i] = saved - kStep;
                const double down = loss_of(mlp, x, y, dropout);
                p[i] = saved;
                const double numeric = (up - down) / (2.0 * kStep);
                INFO("layer " << l << (which ? " bias " : " weight ") << i);
                CHECK(std::abs(numeric - g[i]) <=
                      kAbsTolerance + kRelTolerance * std::abs(numeric));
                ++checked;
            }
        }
    CHECK(checked == mlp.parameter_count());
}
}  // namespace

TEST_CASE("backpropagation matches finite differences", "[nn][mlp]") {
    SECTION("without dropout") { check_gradients({}); }
    SECTION("with input and hidden dropout (fixed masks)") { check_gradients({0.2f, 0.5f, 99}); }
}

TEST_CASE("the paper's network has 100 -> 800 -> 600 -> 91 units", "[nn][mlp]") {
    const Mlp mlp = *make_mlp(kPaperLayerDims, WeightInit::kGlorotUniform, 1);
    CHECK(mlp.dims() == std::vector<int>{100, 800, 600, 91});
    CHECK(mlp.parameter_count() == 100 * 800 + 800 + 800 * 600 + 600 + 600 * 91 + 91);
    const int bad[] = {100};
    CHECK_FALSE(make_mlp(bad, WeightInit::kHeNormal, 1).ok());
}

TEST_CASE("inference applies no dropout and training dropout keeps the mean", "[nn][mlp]") {
    const int dims[] = {4, 64, 2};
    const Mlp mlp = *make_mlp(dims, WeightInit::kHeNormal, 5);
    const MatrixRM x = random_matrix(512, 4, 6);
    MatrixRM a, b;
    mlp_forward(mlp, x, a);
    mlp_forward(mlp, x, b);
    CHECK(a == b);
    MlpWorkspace ws;
    mlp_forward_train(mlp, x, {0.0f, 0.5f, 7}, ws);
    const MatrixRM& mask = ws.masks[1];
    const double kept = (mask.array() > 0).cast<double>().mean();
    // 32768 Bernoulli(0.5) draws: 5 standard deviations is 0.014.
    constexpr double kMaskFractionTolerance = 0.014;
    CHECK(std::abs(kept - 0.5) < kMaskFractionTolerance);
    CHECK(mask.maxCoeff() == 2.0f);
    // Same seed, same masks.
    MlpWorkspace ws2;
    mlp_forward_train(mlp, x, {0.0f, 0.5f, 7}, ws2);
    CHECK(ws2.activations.back() == ws.activations.back());
}

TEST_CASE("the hidden ELU is exact above zero, exp(z) - 1 below, wherever a value sits",
          "[nn][mlp]") {
    // A 13-13-13 network with identity weights and zero biases outputs the
    // ELU of its input; 13 columns put values in every lane of the 16-float
    // blocks and in the odd tail.
    constexpr int kWidth = 13;
    const int dims[] = {kWidth, kWidth, kWidth};
    Mlp mlp = *make_mlp(dims, WeightInit::kHeNormal, 1);
    for (Layer& l : mlp.layers) l.weights.setIdentity(), l.bias.setZero();
    const MatrixRM x = random_matrix(7, kWidth, 8) * 3.0f;
    MatrixRM y;
    mlp_forward(mlp, x, y);
    // float exp is accurate to a few ulp; exp(z) - 1 is near 1 in magnitude at most.
    constexpr double kExpTolerance = 1e-6;
    for (long r = 0; r < x.rows(); ++r)
        for (long c = 0; c < x.cols(); ++c) {
            const float z = x(r, c);
            if (z > 0)
                CHECK(y(r, c) == z);
            else
                CHECK(std::abs(y(r, c) - std::expm1(double(z))) < kExpTolerance);
        }
    // Each row alone, and the rows shifted by one, give the same bits.
    for (long r = 0; r < x.rows(); ++r) {
        MatrixRM one;
        mlp_forward(mlp, x.row(r), one);
        CHECK(one == y.row(r));
    }
    MatrixRM shifted, y_shifted;
    shifted = x.bottomRows(x.rows() - 1);
    mlp_forward(mlp, shifted, y_shifted);
    CHECK(y_shifted == y.bottomRows(x.rows() - 1));
}

TEST_CASE("affine_rows is x W + b, each row alone the same bits", "[nn][affine]") {
    // The paper's shapes and odd ones: whole register tiles, single packets,
    // the padded tail (91 = 5 x 16 + 11; 7 < one packet), row counts off the
    // 8-row tile.
    const long shapes[][3] = {{19, 100, 800}, {11, 800, 600}, {9, 600, 91}, {3, 5, 7}};
    for (const auto& [rows, inputs, outputs] : shapes) {
        const MatrixRM x = random_matrix(rows, inputs, 1), w = random_matrix(inputs, outputs, 2);
        const RowVector b = random_matrix(1, outputs, 3);
        MatrixRM z;
        affine_rows(x, w, b, z);
        REQUIRE(z.rows() == rows);
        REQUIRE(z.cols() == outputs);
        const Eigen::MatrixXd reference =
            (x.cast<double>() * w.cast<double>()).rowwise() + b.cast<double>();
        // float sums of up to 800 products of unit normals: ~sqrt(800) x 2^-24
        // relative per term, far below 1e-3 absolute.
        constexpr double kFloatSumTolerance = 1e-3;
        INFO(rows << " x " << inputs << " x " << outputs);
        CHECK((z.cast<double>() - reference).cwiseAbs().maxCoeff() < kFloatSumTolerance);
        for (long r = 0; r < rows; ++r) {
            MatrixRM one;
            affine_rows(x.row(r), w, b, one);
            CHECK(one == z.row(r));
        }
    }
}

TEST_CASE("float16 weights give the bits of their float32 copy, at every row count",
          "[nn][affine]") {
    // Rows 1 to 20 run every path: the streamed groups of few rows (1, 2, 4),
    // the register tiles of many (12, 4, 1) and the padded tail columns
    // (91 = 5 x 16 + 11, 7 < one packet); 37 inputs are not a whole number
    // of the stream's blocks of 4 rows of W.
    const long shapes[][2] = {{37, 91}, {100, 7}, {9, 40}};
    constexpr long kMaxRows = 20;
    for (const auto& [inputs, outputs] : shapes) {
        // float16-exact weights: the float32 copy holds the same values.
        const HalfMatrixRM halves = random_matrix(inputs, outputs, 5).cast<Eigen::half>();
        const MatrixRM floats = halves.cast<float>();
        const RowVector b = random_matrix(1, outputs, 6);
        const MatrixRM x = random_matrix(kMaxRows, inputs, 7);
        MatrixRM one;
        std::vector<MatrixRM> alone;  // each row through the product by itself
        for (long r = 0; r < kMaxRows; ++r) {
            affine_rows(x.row(r), floats, b, one);
            alone.push_back(one);
        }
        for (long rows = 1; rows <= kMaxRows; ++rows) {
            INFO(rows << " rows x " << inputs << " x " << outputs);
            const MatrixRM xr = x.topRows(rows);
            MatrixRM from_halves, from_floats;
            affine_rows(xr, halves, b, from_halves);
            affine_rows(xr, floats, b, from_floats);
            CHECK(from_halves == from_floats);
            for (long r = 0; r < rows; ++r) CHECK(from_floats.row(r) == alone[std::size_t(r)]);
            const Eigen::MatrixXd reference =
                (xr.cast<double>() * floats.cast<double>()).rowwise() + b.cast<double>();
            constexpr double kFloatSumTolerance = 1e-3;  // as above, for 100 terms at most
            CHECK((from_halves.cast<double>() - reference).cwiseAbs().maxCoeff() <
                  kFloatSumTolerance);
        }
    }
}

TEST_CASE("a network of float16 weights infers the bits of its float32 copy", "[nn][affine]") {
    Mlp wide = *make_mlp(std::vector<int>{21, 48, 33, 9}, WeightInit::kHeNormal, 8);
    Mlp narrow = wide;
    for (std::size_t l = 0; l < wide.layers.size(); ++l) {
        narrow.layers[l].halves = wide.layers[l].weights.cast<Eigen::half>();
        narrow.layers[l].weights = MatrixRM();
        wide.layers[l].weights = narrow.layers[l].float_weights();
        wide.layers[l].bias = random_matrix(1, wide.layers[l].bias.size(), 9);
        narrow.layers[l].bias = wide.layers[l].bias;
    }
    CHECK(narrow.dims() == wide.dims());
    CHECK(narrow.parameter_count() == wide.parameter_count());
    const MatrixRM x = random_matrix(13, 21, 10);
    MatrixRM a, b;
    mlp_forward(wide, x, a);
    mlp_forward(narrow, x, b);
    CHECK(a == b);
    CHECK(a.allFinite());
}

TEST_CASE("inference on many rows, in chunks on the threads, gives each row's own bits",
          "[nn][mlp]") {
    const Mlp mlp = *make_mlp(std::vector<int>{100, 800, 600, 91}, WeightInit::kHeNormal, 12);
    const MatrixRM x = random_matrix(500, 100, 13);  // five chunks and a part
    const int threads = thread_count();
    set_thread_count(2);
    MatrixRM all;
    mlp_forward(mlp, x, all);
    set_thread_count(threads);
    REQUIRE(all.rows() == x.rows());
    REQUIRE(all.cols() == 91);
    MlpBuffers buffers;
    for (long r : {0L, 95L, 96L, 250L, 499L}) {
        MatrixRM one;
        mlp_forward(mlp, MatrixRM(x.row(r)), one, buffers);
        INFO("row " << r);
        CHECK(one == all.row(r));
    }
}
