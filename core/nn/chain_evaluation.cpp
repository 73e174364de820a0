#include "core/nn/chain_evaluation.hpp"

#include <numeric>

#include "core/nn/chain_trainer.hpp"
#include "core/text.hpp"

namespace reachdb::nn {

namespace {
// Motions evaluated at once: big GEMMs, bounded memory (rows x 1001 floats per copy).
constexpr long kChunk = 4096;

struct Sums {
    std::vector<double> tf_raw = std::vector<double>(kNetworkCount, 0.0);
    std::vector<double> tf_norm = tf_raw, ch_raw = tf_raw, ch_norm = tf_raw;
};

void add_errors(const MatrixRM& pred, const MatrixRM& truth, const Normalizer& norm, double& raw,
                double& normalized) {
    const RowVector inv = norm.stddev.cwiseInverse();
    for (long r = 0; r < pred.rows(); ++r) {
        const RowVector d = pred.row(r) - truth.row(r);
        raw += double(d.squaredNorm());
        normalized += double(d.cwiseProduct(inv).squaredNorm());
    }
}

ChainAccuracy finish(const Sums& s, long motions) {
    ChainAccuracy a;
    a.motions = motions;
    const double per_network = double(motions) * kPoseDims;
    auto mean_of = [&](const std::vector<double>& sums, std::vector<double>& out) {
        double total = 0;
        for (double v : sums) {
            out.push_back(motions > 0 ? v / per_network : NAN);
            total += v;
        }
        return motions > 0 ? total / (per_network * kNetworkCount) : NAN;
    };
    a.teacher_forced_raw_mean = mean_of(s.tf_raw, a.teacher_forced_raw);
    a.teacher_forced_normalized_mean = mean_of(s.tf_norm, a.teacher_forced_normalized);
    a.chained_raw_mean = mean_of(s.ch_raw, a.chained_raw);
    a.chained_normalized_mean = mean_of(s.ch_norm, a.chained_normalized);
    return a;
}

// Ground-truth keyframes and conditions of some rows.
void gather(const ChainDataset& d, std::span<const long> rows, MatrixRM& keyframes,
            MatrixRM& conditions) {
    keyframes.resize(long(rows.size()), d.keyframes.cols());
    conditions.resize(long(rows.size()), d.conditions.cols());
    for (long r = 0; r < long(rows.size()); ++r) {
        keyframes.row(r) = d.keyframes.row(rows[std::size_t(r)]);
        conditions.row(r) = d.conditions.row(rows[std::size_t(r)]);
    }
}
}  // namespace

Result<std::vector<long>> validation_rows(const NetworkChain& chain, const ChainDataset& dataset) {
    if (dataset.size() != chain.dataset.motions || dataset_hash(dataset) != chain.dataset.hash)
        return Error{cat("dataset of ", dataset.size(),
                         " motions is not the one the model was trained on (",
                         chain.dataset.motions, " motions, '", chain.dataset.label,
                         "'): its validation split is unknown")};
    return training_split(chain.dataset, chain.params).validation;
}

HeldOut held_out_rows(const NetworkChain& chain, const ChainDataset& dataset) {
    const long trained = chain.dataset.motions;
    HeldOut out;
    if (trained > 0 && trained <= dataset.size()) {
        const ChainDataset prefix{dataset.keyframes.topRows(trained),
                                  dataset.conditions.topRows(trained)};
        if (auto rows = validation_rows(chain, prefix)) {
            out.trained_here = true;
            out.rows = std::move(*rows);
            for (long r = trained; r < dataset.size(); ++r) out.rows.push_back(r);
            return out;
        }
    }
    out.rows.resize(std::size_t(dataset.size()));
    std::iota(out.rows.begin(), out.rows.end(), 0L);
    return out;
}

ChainAccuracy evaluate_accuracy(const NetworkChain& chain, const ChainDataset& dataset,
                                std::span<const long> rows) {
    Sums s;
    MatrixRM truth, conditions, chained, input, output, target;
    for (std::size_t start = 0; start < rows.size(); start += kChunk) {
        const auto chunk = rows.subspan(start, std::min<std::size_t>(kChunk, rows.size() - start));
        gather(dataset, chunk, truth, conditions);
        const long n = truth.rows();
        run_chain(chain, truth.leftCols(kPoseDims), conditions, chained);
        input.resize(n, kInputDims);
        input.rightCols(kConditionDims) = conditions;
        for (int i = 0; i < kNetworkCount; ++i) {
            const NetworkModel& net = chain.networks[std::size_t(i)];
            // Teacher-forced: the network's own output, as its training loss saw it.
            input.leftCols(kPoseDims) = truth.middleCols(i * kPoseDims, kPoseDims);
            input.rightCols(kConditionDims) = conditions;
            if (chain.params.goal_input == GoalInput::kFromPalm) goal_from_palm(input);
            predict(net, input, output);
            if (chain.params.outputs == TrainingOutputs::kChange)
                output += input.leftCols(kPoseDims);
            target = truth.middleCols((i + 1) * kPoseDims, kPoseDims);
            add_errors(output, target, net.output_norm, s.tf_raw[std::size_t(i)],
                       s.tf_norm[std::size_t(i)]);
            // Chained: what synthesis produces (quaternions renormalised).
            output = chained.middleCols((i + 1) * kPoseDims, kPoseDims);
            add_errors(output, target, net.output_norm, s.ch_raw[std::size_t(i)],
                       s.ch_norm[std::size_t(i)]);
        }
    }
    return finish(s, long(rows.size()));
}

ChainAccuracy evaluate_mean_baseline(const NetworkChain& chain, const ChainDataset& dataset,
                                     std::span<const long> rows) {
    Sums s;
    MatrixRM truth, conditions, output, target;
    for (std::size_t start = 0; start < rows.size(); start += kChunk) {
        const auto chunk = rows.subspan(start, std::min<std::size_t>(kChunk, rows.size() - start));
        gather(dataset, chunk, truth, conditions);
        for (int i = 0; i < kNetworkCount; ++i) {
            const NetworkModel& net = chain.networks[std::size_t(i)];
            output = net.output_norm.mean.replicate(truth.rows(), 1);
            if (chain.params.outputs == TrainingOutputs::kChange)
                output += truth.middleCols(i * kPoseDims, kPoseDims);
            target = truth.middleCols((i + 1) * kPoseDims, kPoseDims);
            add_errors(output, target, net.output_norm, s.tf_raw[std::size_t(i)],
                       s.tf_norm[std::size_t(i)]);
        }
    }
    s.ch_raw = s.tf_raw;
    s.ch_norm = s.tf_norm;
    return finish(s, long(rows.size()));
}

}  // namespace reachdb::nn
