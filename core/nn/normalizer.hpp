#pragma once
// Per-dimension standardisation with the training set's mean and standard
// deviation (paper, section 2.3), stored with the weights.
#include "core/nn/mlp.hpp"

namespace reachdb::nn {

// Floor of the standard deviation a dimension is divided by. A pose or
// parameter that varies by less than 1 cm or ~1 degree (a quaternion
// component of 0.01) over the training set carries no signal worth
// amplifying: keyframe 1 of a minimum-jerk reach has moved under 1 % of the
// way, so many of network 1's inputs vary by ~1e-4, and dividing by that
// would blow the previous network's small prediction errors up ~100x in the
// chain. Constant dimensions are then only centred.
inline constexpr float kMinStandardDeviation = 1e-2f;

struct Normalizer {
    RowVector mean;    // 1 by #dims
    RowVector stddev;  // 1 by #dims, >= kMinStandardDeviation

    int dims() const { return int(mean.size()); }
    // In place: (x - mean) / stddev, row by row.
    void normalize(MatrixRM& x) const;
    // In place: x * stddev + mean.
    void denormalize(MatrixRM& x) const;
};

// Statistics of the rows of data (#samples by #dims), accumulated in double
// in row order so the result does not depend on the thread count.
Normalizer fit_normalizer(const MatrixRM& data);

// The identity transform of a size.
Normalizer identity_normalizer(int dims);

}  // namespace reachdb::nn
