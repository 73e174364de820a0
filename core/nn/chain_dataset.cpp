#include "core/nn/chain_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include "core/nn/random.hpp"
#include "core/text.hpp"

namespace reachdb::nn {

namespace {
constexpr std::uint64_t kSplitStream = 0x5350;

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}
}  // namespace

RowVector condition_row(const ReachParams& params) {
    const NetworkInput in = pack_network_input(PoseVector{}, params);
    RowVector row(kConditionDims);
    for (int c = 0; c < kConditionDims; ++c) row[c] = in[std::size_t(kPoseDims + c)];
    return row;
}

Result<ChainDataset> make_chain_dataset(std::span<const Motion> motions) {
    ChainDataset d;
    const long n = long(motions.size());
    d.keyframes.resize(n, kKeyframeCount * kPoseDims);
    d.conditions.resize(n, kConditionDims);
    for (long m = 0; m < n; ++m) {
        const Motion& motion = motions[std::size_t(m)];
        if (int(motion.keyframes.size()) != kKeyframeCount)
            return Error{cat("motion ", m, " has ", motion.keyframes.size(),
                             " keyframes: valid is ", kKeyframeCount)};
        if (Status s = motion.params.validate(); !s.ok())
            return Error{cat("motion ", m, ": ", s.error().message), s.error().kind};
        for (int k = 0; k < kKeyframeCount; ++k)
            for (int c = 0; c < kPoseDims; ++c) {
                const float v = motion.keyframes[std::size_t(k)][std::size_t(c)];
                if (!std::isfinite(v))
                    return Error{
                        cat("motion ", m, " keyframe ", k, " entry ", c, " is not finite")};
                d.keyframes(m, k * kPoseDims + c) = v;
            }
        d.conditions.row(m) = condition_row(motion.params);
    }
    return d;
}

std::uint64_t dataset_hash(const ChainDataset& d) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    const long dims[2] = {d.keyframes.rows(), d.keyframes.cols()};
    h = fnv1a(h, dims, sizeof dims);
    h = fnv1a(h, d.keyframes.data(), std::size_t(d.keyframes.size()) * sizeof(float));
    h = fnv1a(h, d.conditions.data(), std::size_t(d.conditions.size()) * sizeof(float));
    return h;
}

DataSplit split_dataset(long count, double validation_fraction, std::uint64_t seed) {
    std::vector<long> rows(static_cast<std::size_t>(std::max(0L, count)));
    std::iota(rows.begin(), rows.end(), 0L);
    Rng rng(seed, kSplitStream);
    shuffle(std::span<long>(rows), rng);
    // At least one validation motion when there are two or more, so early stopping has data.
    long n_val = long(std::llround(validation_fraction * double(count)));
    if (count >= 2)
        n_val = std::clamp(n_val, 1L, count - 1);
    else
        n_val = 0;
    DataSplit split;
    split.validation.assign(rows.begin(), rows.begin() + n_val);
    split.training.assign(rows.begin() + n_val, rows.end());
    // Sorted rows read the dataset in memory order; the trainer shuffles anyway.
    std::sort(split.validation.begin(), split.validation.end());
    std::sort(split.training.begin(), split.training.end());
    return split;
}

Result<DataSplit> explicit_split(long count, std::vector<long> validation_rows) {
    const long n_val = long(validation_rows.size());
    if (n_val < 1 || n_val >= count)
        return Error{cat("split of ", count, " motions with ", n_val,
                         " held out: valid is at least one motion for training and one for "
                         "validation")};
    DataSplit split;
    split.training.reserve(std::size_t(count - n_val));
    long next = 0;
    for (long i = 0; i < n_val; ++i) {
        const long row = validation_rows[std::size_t(i)];
        if (row < next || row >= count)
            return Error{cat("validation row ", row, " at position ", i,
                             " is out of order or range: valid rows are sorted, unique, 0 to ",
                             count - 1)};
        for (; next < row; ++next) split.training.push_back(next);
        next = row + 1;
    }
    for (; next < count; ++next) split.training.push_back(next);
    split.validation = std::move(validation_rows);
    return split;
}

SupervisedSet network_set(const ChainDataset& d, int network, std::span<const long> rows) {
    return network_set(d, network, rows, d.keyframes.middleCols(network * kPoseDims, kPoseDims));
}

SupervisedSet network_set(const ChainDataset& d, int network, std::span<const long> rows,
                          const MatrixRM& input_poses) {
    SupervisedSet s;
    const long n = long(rows.size());
    s.inputs.resize(n, kInputDims);
    s.targets.resize(n, kPoseDims);
    for (long r = 0; r < n; ++r) {
        const long m = rows[std::size_t(r)];
        s.inputs.row(r).head(kPoseDims) = input_poses.row(m);
        s.inputs.row(r).tail(kConditionDims) = d.conditions.row(m);
        s.targets.row(r) = d.keyframes.row(m).segment((network + 1) * kPoseDims, kPoseDims);
    }
    return s;
}

SupervisedSet recipe_set(const ChainDataset& d, int network, std::span<const long> rows,
                         const TrainParams& recipe, const MatrixRM* input_poses) {
    SupervisedSet s =
        input_poses ? network_set(d, network, rows, *input_poses) : network_set(d, network, rows);
    if (recipe.goal_input == GoalInput::kFromPalm) goal_from_palm(s.inputs);
    if (recipe.outputs == TrainingOutputs::kChange) s.targets -= s.inputs.leftCols(kPoseDims);
    return s;
}

DataNormalizers data_normalizers(const ChainDataset& d, const DataSplit& split,
                                 const TrainParams& recipe) {
    const auto unknown = [](int dims) {
        const RowVector nan = RowVector::Constant(dims, NAN);
        return Normalizer{nan, nan};
    };
    DataNormalizers n;
    for (int i = 0; i < kNetworkCount; ++i) {
        // Network 0's input is the standing start whatever the recipe.
        const bool exact_input = i == 0 || recipe.inputs == TrainingInputs::kGroundTruth;
        const bool exact_target = exact_input || recipe.outputs == TrainingOutputs::kPose;
        if (!exact_input && !exact_target) {
            n.inputs.push_back(unknown(kInputDims));
            n.targets.push_back(unknown(kPoseDims));
            continue;
        }
        // With chained inputs and pose outputs the target is the true keyframe i + 1
        // whatever the input: the teacher-forced set gives it.
        const SupervisedSet s = recipe_set(d, i, split.training, recipe);
        n.inputs.push_back(exact_input ? fit_normalizer(s.inputs) : unknown(kInputDims));
        n.targets.push_back(fit_normalizer(s.targets));
    }
    return n;
}

}  // namespace reachdb::nn
