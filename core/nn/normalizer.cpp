#include "core/nn/normalizer.hpp"

#include <algorithm>
#include <cmath>

namespace reachdb::nn {

void Normalizer::normalize(MatrixRM& x) const {
    const RowVector inv = stddev.cwiseInverse();
    x.rowwise() -= mean;
    x.array().rowwise() *= inv.array();
}

void Normalizer::denormalize(MatrixRM& x) const {
    x.array().rowwise() *= stddev.array();
    x.rowwise() += mean;
}

Normalizer fit_normalizer(const MatrixRM& data) {
    const long n = data.rows(), d = data.cols();
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(d), sq = Eigen::RowVectorXd::Zero(d);
    for (long r = 0; r < n; ++r) sum += data.row(r).cast<double>();
    const Eigen::RowVectorXd mean = n > 0 ? Eigen::RowVectorXd(sum / double(n)) : sum;
    // Two passes: the variance about the mean, not E[x^2] - E[x]^2, which cancels badly.
    for (long r = 0; r < n; ++r) sq += (data.row(r).cast<double>() - mean).array().square().matrix();
    Normalizer norm{mean.cast<float>(), RowVector::Ones(d)};
    for (long c = 0; c < d; ++c) {
        const double sd = n > 0 ? std::sqrt(sq[c] / double(n)) : 0.0;
        norm.stddev[c] = std::max(kMinStandardDeviation, float(sd));
    }
    return norm;
}

Normalizer identity_normalizer(int dims) {
    return {RowVector::Zero(dims), RowVector::Ones(dims)};
}

}  // namespace reachdb::nn
