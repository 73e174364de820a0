#pragma once
// Per-dimension standardisation with the training set's mean and standard
// deviation (paper, section 2.3), stored with the weights.
#include "core/nn/mlp.hpp"

namespace reachdb::nn {

// A dimension whose training values barely vary (a joint the generator never
// moves, a height held fixed) would be divided by ~0; below this standard
// deviation it is only centred. 1e-4 is far below any pose or parameter's
// real spread (radians / metres), far above float noise.
inline constexpr float kMinStandardDeviation = 1e-4f;

struct Normalizer {
    RowVector mean;    // 1 by #dims
    RowVector stddev;  // 1 by #dims, >= kMinStandardDeviation or exactly 1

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
