// End to end on synthetic ground truth: dataset -> chain training (with
// progress and resume) -> accuracy against the trivial baseline -> synthesis.
#include <catch2/catch.hpp>

#include "core/forward_kinematics.hpp"
#include "core/nn/chain_evaluation.hpp"
#include "core/nn/chain_trainer.hpp"
#include "core/nn/ik_correction.hpp"
#include "core/nn/keyframe_spline.hpp"
#include "core/nn/synthesis.hpp"
#include "core/postures.hpp"
#include "exporters/model_file.hpp"
#include "tests/nn/quick_chain.hpp"
#include "tests/nn/synthetic_motions.hpp"

using namespace reachdb;
using namespace reachdb::nn;
using test::quick_params;
using test::train_quick;

namespace {
// The IK's own tolerance is 0.2 mm; the synthetic goals are all within reach,
// 5 mm leaves room for an IK that stops at its iteration limit.
constexpr double kHandOnGoalM = 0.005;
// Legs re-solved by two-bone IK onto the planted ankles: heel and toe tips
// stay put to float rounding of the pose vector (1e-7 rad x ~1 m lever).
constexpr double kFeetPlantedM = 1e-4;
// The hand loss (10,1) must cut the chained end palm error by a clear
// margin (measured 25.1 against 32.5 mm: 0.77; with 1,1 it rose to 39.6 mm,
// the rotation term outweighing the palm's).
constexpr double kHandLossGain = 0.9;

// Mean palm to goal distance at the chain's last keyframe (before any IK), metres.
double mean_end_palm_error_m(const NetworkChain& chain, const std::vector<Motion>& motions,
                             const std::vector<long>& rows) {
    const ChainDataset d = *make_chain_dataset(motions);
    MatrixRM starts(long(rows.size()), kPoseDims), conditions(long(rows.size()), kConditionDims),
        keyframes;
    for (std::size_t r = 0; r < rows.size(); ++r) {
        starts.row(long(r)) = d.keyframes.row(rows[r]).head(kPoseDims);
        conditions.row(long(r)) = d.conditions.row(rows[r]);
    }
    run_chain(chain, starts, conditions, keyframes);
    double sum = 0;
    for (std::size_t r = 0; r < rows.size(); ++r) {
        const Motion& m = motions[std::size_t(rows[r])];
        const Skeleton sk = *make_skeleton(m.params.height_m);
        const auto last = keyframes.row(long(r)).tail(kPoseDims);
        const Pose pose = *unpack_pose(std::span<const float>(last.data(), kPoseDims));
        sum += (palm_position_ws(sk, forward_kinematics(sk, pose)) - m.params.goal_ws).norm();
    }
    return sum / double(rows.size());
}
}  // namespace

TEST_CASE("a briefly trained chain beats predicting the mean", "[nn][chain]") {
    const std::vector<Motion> motions = test::synthetic_motions(400, 21);
    const ChainDataset d = *make_chain_dataset(motions);
    const TrainParams p = quick_params(15);
    ChainTrainingState s = *start_chain_training(d, p, "synthetic 400");
    std::vector<ChainProgress> reports;
    REQUIRE(train_chain(d, s, [&](const ChainProgress& r) {
                reports.push_back(r);
                return true;
            }).ok());
    REQUIRE(reports.size() == std::size_t(kNetworkCount * 15));
    CHECK(reports.front().network == 0);
    CHECK(reports.front().epoch.epoch == 1);
    CHECK(reports.back().network == kNetworkCount - 1);
    CHECK(reports.back().eta_s == 0);
    CHECK(reports.front().eta_s > 0);
    CHECK(reports.front().epoch.samples_per_s > 0);
    ChainProgress sample = reports[16];
    sample.eta_s = 3725;
    CHECK(format_progress(sample, 15).find("network 2/10 epoch 2/15: loss ") == 0);
    CHECK(format_progress(sample, 15).find("samples/s, ETA 1h02m") != std::string::npos);
    const NetworkChain chain = *finish_chain(s);
    CHECK(chain.dataset.motions == 400);
    CHECK(chain.dataset.validation_motions == 40);

    const std::vector<long> held_out = *validation_rows(chain, d);
    CHECK(held_out == split_dataset(d.size(), p.validation_fraction, p.seed).validation);
    CHECK(validation_rows(chain, *make_chain_dataset(test::synthetic_motions(400, 22)))
              .error()
              .message.find("is not the one the model was trained on") != std::string::npos);
    // The library it was trained on gives its split; grown since, the new rows
    // too; a library it never saw is held out whole.
    const HeldOut own = held_out_rows(chain, d);
    CHECK(own.trained_here);
    CHECK(own.rows == held_out);
    std::vector<Motion> grown_motions = motions;
    for (const Motion& m : test::synthetic_motions(30, 23)) grown_motions.push_back(m);
    const HeldOut grown = held_out_rows(chain, *make_chain_dataset(grown_motions));
    CHECK(grown.trained_here);
    REQUIRE(grown.rows.size() == held_out.size() + 30);
    CHECK(grown.rows.back() == 429);
    const HeldOut foreign =
        held_out_rows(chain, *make_chain_dataset(test::synthetic_motions(50, 22)));
    CHECK_FALSE(foreign.trained_here);
    CHECK(foreign.rows.size() == 50);
    const ChainAccuracy acc = evaluate_accuracy(chain, d, held_out);
    const ChainAccuracy base = evaluate_mean_baseline(chain, d, held_out);
    INFO("teacher-forced " << acc.teacher_forced_normalized_mean << ", chained "
                           << acc.chained_normalized_mean << ", mean baseline "
                           << base.chained_normalized_mean);
    // The map is smooth and noise-free: teacher-forced, a quarter of the
    // baseline error is a loose bar for 15 epochs of a small network; chained,
    // errors compound over 10 networks (measured 0.027 vs 0.097), so half.
    constexpr double kTeacherForcedBar = 0.25;
    constexpr double kChainedBar = 0.5;
    CHECK(acc.teacher_forced_normalized_mean <
          kTeacherForcedBar * base.teacher_forced_normalized_mean);
    CHECK(acc.chained_normalized_mean < kChainedBar * base.chained_normalized_mean);
    CHECK(acc.chained_raw_mean < kChainedBar * base.chained_raw_mean);
    CHECK(acc.teacher_forced_raw.size() == std::size_t(kNetworkCount));

    SECTION("chained training inputs lower the chained error") {
        TrainParams pg = p;
        pg.inputs = TrainingInputs::kGroundTruth;
        const ChainAccuracy without = evaluate_accuracy(train_quick(d, pg), d, held_out);
        INFO("chained MSE, ground-truth inputs " << without.chained_raw_mean << ", chained inputs "
                                                 << acc.chained_raw_mean);
        CHECK(acc.chained_raw_mean < without.chained_raw_mean);
    }

    SECTION("the hand loss brings the chained palm nearer the goal") {
        TrainParams ph = p;
        ph.hand_loss = {10, 1};
        const NetworkChain hand = train_quick(d, ph);
        const double with_m = mean_end_palm_error_m(hand, motions, held_out);
        const double without_m = mean_end_palm_error_m(chain, motions, held_out);
        INFO("end palm to goal, chained: pose MSE " << without_m << " m, with the hand loss "
                                                    << with_m << " m");
        CHECK(with_m < kHandLossGain * without_m);
        CHECK(hand.params.hand_loss.position_weight == 10);
    }

    SECTION("the hand loss on the last network leaves the networks before as the pose MSE's") {
        TrainParams ph = p;
        ph.hand_loss = {10, 1};
        ph.hand_loss.networks = 1;
        const NetworkChain last = train_quick(d, ph);
        const auto same = [](const NetworkModel& a, const NetworkModel& b) {
            for (std::size_t l = 0; l < a.mlp.layers.size(); ++l)
                if (a.mlp.layers[l].weights != b.mlp.layers[l].weights ||
                    a.mlp.layers[l].bias != b.mlp.layers[l].bias)
                    return false;
            return true;
        };
        for (int i = 0; i + 1 < kNetworkCount; ++i) {
            INFO("network " << i + 1);
            CHECK(same(last.networks[std::size_t(i)], chain.networks[std::size_t(i)]));
        }
        CHECK_FALSE(same(last.networks.back(), chain.networks.back()));
        CHECK(mean_end_palm_error_m(last, motions, held_out) <
              mean_end_palm_error_m(chain, motions, held_out));
    }

    SECTION("change outputs and the goal from the palm: as the chain runs them") {
        TrainParams pc = p;
        pc.outputs = TrainingOutputs::kChange;
        pc.goal_input = GoalInput::kFromPalm;
        const NetworkChain change = train_quick(d, pc);
        const ChainAccuracy c = evaluate_accuracy(change, d, held_out);
        INFO("chained raw MSE: pose outputs " << acc.chained_raw_mean << ", change outputs "
                                              << c.chained_raw_mean);
        CHECK(c.chained_raw_mean < kChainedBar * base.chained_raw_mean);
        // Network 1 by hand: its input's goal minus the start's palm, the
        // start + its denormalised output, quaternions renormalised.
        MatrixRM starts = d.keyframes.topRows(4).leftCols(kPoseDims), keyframes, output;
        run_chain(change, starts, d.conditions.topRows(4), keyframes);
        MatrixRM input(4, kInputDims);
        input << starts, d.conditions.topRows(4);
        const Motion& first = motions.front();
        const Skeleton sk = *make_skeleton(first.params.height_m);
        const Vec3 start_palm =
            palm_position_ws(sk, forward_kinematics(sk, *unpack_pose(first.keyframes[0])));
        goal_from_palm(input);
        for (int a = 0; a < 3; ++a)
            CHECK(input(0, kInputGoalPosIndex + a) ==
                  Approx(first.params.goal_ws[a] - start_palm[a]).margin(1e-5));
        predict(change.networks[0], input, output);
        output += starts;
        renormalize_quaternions(output);
        CHECK((output - keyframes.middleCols(kPoseDims, kPoseDims)).cwiseAbs().maxCoeff() < 1e-5f);
    }

    SECTION("synthesis produces motions following the minimum-jerk duration rule") {
        Rng rng(99);
        std::vector<ReachParams> requests;
        for (int i = 0; i < 6; ++i) requests.push_back(test::random_request(rng));
        SynthesisParams sp;
        sp.fps = 60;
        const auto out = synthesize(chain, requests, sp);
        REQUIRE(out.ok());
        REQUIRE(out->size() == requests.size());
        for (std::size_t i = 0; i < out->size(); ++i) {
            const SynthesizedMotion& m = (*out)[i];
            CHECK(m.motion.source == MotionSource::kNetwork);
            CHECK(int(m.motion.keyframes.size()) == kKeyframeCount);
            CHECK(m.motion.frames.size() == std::size_t(std::lround(m.motion.duration_s * 60)) + 1);
            CHECK(m.motion.frames.front() == m.motion.keyframes.front());
            CHECK_FALSE(m.post_processed);  // no corrector given
            CHECK(m.after.hand_position_m == m.before.hand_position_m);
            // Duration from the palm path of the keyframes' spline by the
            // timing rule, rounded up to a whole frame (the clip's frames
            // are held still at the ends, so their path is shorter).
            const Skeleton sk = *make_skeleton(requests[i].height_m);
            const auto spline = fit_keyframe_spline(m.motion.keyframes);
            REQUIRE(spline.ok());
            constexpr int kSamples = 600;
            double length = 0;
            for (int s = 1; s <= kSamples; ++s)
                length +=
                    (palm_position_ws(
                         sk, forward_kinematics(
                                 sk, *unpack_pose(evaluate_pose(*spline, double(s) / kSamples)))) -
                     palm_position_ws(
                         sk, forward_kinematics(sk, *unpack_pose(evaluate_pose(
                                                        *spline, double(s - 1) / kSamples)))))
                        .norm();
            const double t = clip_duration_s(length, requests[i].velocity_mps);
            // The path measured on 64 spline samples vs 600 differs by < 2 %.
            constexpr double kPathSamplingTolerance = 0.02;
            CHECK(m.motion.duration_s >= t * (1 - kPathSamplingTolerance));
            CHECK(m.motion.duration_s <= t * (1 + kPathSamplingTolerance) + 1.0 / 60);
            CHECK(std::isfinite(m.motion.metrics.hand_position_error_m));
        }
        // Post-processing with the whole-body IK: the palm goes onto the goal
        // and the feet stay where they stand, in every frame.
        SynthesisParams with_ik = sp;
        with_ik.corrector = make_ik_corrector();
        const auto corrected = synthesize(chain, requests, with_ik);
        REQUIRE(corrected.ok());
        for (std::size_t i = 0; i < corrected->size(); ++i) {
            const SynthesizedMotion& m = (*corrected)[i];
            INFO("request " << i << ": hand " << m.before.hand_position_m << " -> "
                            << m.after.hand_position_m << " m, feet " << m.before.foot_slide_m
                            << " -> " << m.after.foot_slide_m << " m");
            CHECK(m.post_processed);
            CHECK(m.before.hand_position_m == (*out)[i].before.hand_position_m);
            CHECK(m.after.hand_position_m < kHandOnGoalM);
            CHECK(m.after.foot_slide_m < kFeetPlantedM);
            CHECK(m.motion.metrics.hand_position_error_m == m.after.hand_position_m);
            CHECK(m.motion.frames.front() == (*out)[i].motion.frames.front());
            // No pop: a jump would put much of the correction into one frame; the
            // blend spreads it, so the largest palm step grows by under a quarter of it.
            const Skeleton sk = *make_skeleton(requests[i].height_m);
            auto max_step = [&](const std::vector<PoseVector>& frames) {
                double worst = 0;
                Vec3 previous = Vec3::Zero();
                for (std::size_t f = 0; f < frames.size(); ++f) {
                    const Vec3 palm =
                        palm_position_ws(sk, forward_kinematics(sk, *unpack_pose(frames[f])));
                    if (f > 0) worst = std::max(worst, (palm - previous).norm());
                    previous = palm;
                }
                return worst;
            };
            constexpr double kPopFraction = 0.25;
            CHECK(max_step(m.motion.frames) <=
                  max_step((*out)[i].motion.frames) + kPopFraction * m.before.hand_position_m);
        }

        // The same request alone gives the same motion as in the batch, bit
        // for bit: a 1-row product streams the weights where a 6-row one
        // tiles them, in the same operations per output (core/nn/affine.hpp).
        const auto single = synthesize(chain, std::span(requests).subspan(2, 1), sp);
        REQUIRE(single.ok());
        CHECK((*single)[0].motion.frames == (*out)[2].motion.frames);
    }
}

namespace {
// An untrained chain of the right shape (hidden widths 24 and 16 take
// affine_rows' whole-packet and padded-tail paths) and the starts and
// conditions of `rows` random requests.
struct ChainRows {
    NetworkChain chain;
    MatrixRM starts, conditions;
};
ChainRows untrained_chain_rows(long rows, Rng& rng) {
    ChainRows out{{}, MatrixRM(rows, kPoseDims), MatrixRM(rows, kConditionDims)};
    const int dims[] = {kInputDims, 24, 16, kPoseDims};
    for (int i = 0; i < kNetworkCount; ++i) {
        out.chain.networks.push_back({*make_mlp(dims, WeightInit::kHeNormal, std::uint64_t(i)),
                                      identity_normalizer(kInputDims),
                                      identity_normalizer(kPoseDims)});
        out.chain.metrics.emplace_back();
    }
    for (long r = 0; r < rows; ++r) {
        const ReachParams p = test::random_request(rng);
        const PoseVector start = pack_pose(standing_pose(*make_skeleton(p.height_m)));
        for (int c = 0; c < kPoseDims; ++c) out.starts(r, c) = start[std::size_t(c)];
        out.conditions.row(r) = condition_row(p);
    }
    return out;
}
}  // namespace

TEST_CASE("a row's keyframes do not depend on the rows chained with it", "[nn][chain]") {
    // Many chunks of run_chain (96 rows), so chunks, threads and the last
    // partial chunk all occur.
    Rng rng(9);
    const auto [chain, starts, conditions] = untrained_chain_rows(600, rng);
    REQUIRE(chain.validate().ok());
    MatrixRM all;
    run_chain(chain, starts, conditions, all);
    // Blocks of any size anywhere in the batch, on one thread and on two.
    for (int threads : {1, 2}) {
        const ThreadScope scope(threads);
        for (long count : {1L, 3L, 4L, 13L, 70L})
            for (long first : {0L, 3L, 94L, 257L, 599L - count}) {
                MatrixRM part;
                run_chain(chain, starts.middleRows(first, count),
                          conditions.middleRows(first, count), part);
                INFO(threads << " threads, rows " << first << " to " << first + count - 1);
                CHECK(part == all.middleRows(first, count));
            }
    }
    // synthesize: a request alone gives the bits it has in a batch.
    std::vector<ReachParams> requests;
    for (int i = 0; i < 9; ++i) requests.push_back(test::random_request(rng));
    SynthesisParams sp;
    sp.post_process = false;
    const auto batch = synthesize(chain, requests, sp);
    REQUIRE(batch.ok());
    for (std::size_t i : {std::size_t(0), std::size_t(5), std::size_t(8)}) {
        const auto alone = synthesize(chain, std::span(requests).subspan(i, 1), sp);
        REQUIRE(alone.ok());
        CHECK((*alone)[0].motion.keyframes == (*batch)[i].motion.keyframes);
        CHECK((*alone)[0].motion.frames == (*batch)[i].motion.frames);
    }
}

TEST_CASE("a float16 chain's keyframes are the bits of its float32 copy, in any block of rows",
          "[nn][chain]") {
    Rng rng(10);
    auto [chain, starts, conditions] = untrained_chain_rows(200, rng);
    round_weights(chain, WeightPrecision::kFloat16);  // held as float16 where the build can
    NetworkChain wide = chain;                        // the same values as float32
    for (NetworkModel& m : wide.networks)
        for (Layer& l : m.mlp.layers) l.weights = l.float_weights(), l.halves = {};
    MatrixRM all;
    run_chain(wide, starts, conditions, all);
    for (int threads : {1, 2}) {
        const ThreadScope scope(threads);
        // 1-15 rows stream the weights, 16 and more tile them, 200 are 3 chunks.
        for (long count : {1L, 2L, 3L, 7L, 15L, 16L, 29L, 200L}) {
            MatrixRM part;
            run_chain(chain, starts.topRows(count), conditions.topRows(count), part);
            INFO(threads << " threads, " << count << " rows");
            CHECK(part == all.topRows(count));
        }
    }
}

TEST_CASE("chain training resumes from a checkpoint file to the same model", "[nn][chain]") {
    const std::vector<Motion> motions = test::synthetic_motions(60, 3);
    const ChainDataset d = *make_chain_dataset(motions);
    TrainParams p = quick_params(2);
    p.hidden_dims = {16, 16};
    const std::string straight = encode_model(train_quick(d, p));

    ChainTrainingState s = *start_chain_training(d, p, "synthetic");
    int calls = 0;
    REQUIRE(train_chain(d, s, [&](const ChainProgress&) { return ++calls < 7; }).ok());
    CHECK(calls == 7);
    CHECK(s.current == 3);  // networks 0-2 done (6 epochs), network 3 after 1 epoch
    auto restored = decode_checkpoint(encode_checkpoint(s), "checkpoint");
    REQUIRE(restored.ok());
    REQUIRE(train_chain(d, *restored, {}).ok());
    CHECK(encode_model(*finish_chain(*restored)) == straight);

    SECTION("but not on other data") {
        const ChainDataset other = *make_chain_dataset(test::synthetic_motions(60, 4));
        auto again = decode_checkpoint(encode_checkpoint(s), "checkpoint");
        const Status st = train_chain(other, *again, {});
        REQUIRE_FALSE(st.ok());
        CHECK(st.error().message.find("is not the one training started on") != std::string::npos);
    }
    CHECK(finish_chain(s).error().message.find("network 3 of 10") != std::string::npos);
}

TEST_CASE("chained training feeds each network its predecessors' predictions", "[nn][chain]") {
    const ChainDataset d = *make_chain_dataset(test::synthetic_motions(60, 3));
    TrainParams p = quick_params(2);
    p.hidden_dims = {16, 16};
    p.inputs = TrainingInputs::kGroundTruth;
    const NetworkChain teacher = train_quick(d, p);
    p.inputs = TrainingInputs::kChained;
    const NetworkChain chained = train_quick(d, p);
    // Network 1 sees the true start pose either way; network 2 on sees the
    // predictions, so its input normaliser's pose part moves while the
    // reach parameters' part (the same columns of the dataset) stays.
    CHECK(chained.networks[0].mlp.layers[0].weights == teacher.networks[0].mlp.layers[0].weights);
    for (int i = 1; i < kNetworkCount; ++i) {
        const Normalizer &a = chained.networks[std::size_t(i)].input_norm,
                         &b = teacher.networks[std::size_t(i)].input_norm;
        CHECK(a.mean.head(kPoseDims) != b.mean.head(kPoseDims));
        CHECK(a.mean.tail(kConditionDims) == b.mean.tail(kConditionDims));
    }

    ChainTrainingState s = *start_chain_training(d, p, "synthetic");
    int calls = 0;
    REQUIRE(train_chain(d, s, [&](const ChainProgress&) { return ++calls < 9; }).ok());
    auto restored = decode_checkpoint(encode_checkpoint(s), "checkpoint");
    REQUIRE(restored.ok());
    CHECK(restored->params.inputs == TrainingInputs::kChained);
    REQUIRE(train_chain(d, *restored, {}).ok());  // recomputes the predictions of networks 1-4
    CHECK(encode_model(*finish_chain(*restored)) == encode_model(chained));
}

TEST_CASE("the dataset refuses motions without 11 keyframes", "[nn][chain]") {
    std::vector<Motion> motions = test::synthetic_motions(3, 1);
    motions[1].keyframes.pop_back();
    const auto d = make_chain_dataset(motions);
    REQUIRE_FALSE(d.ok());
    CHECK(d.error().message == "motion 1 has 10 keyframes: valid is 11");
    const DataSplit split = split_dataset(10, 0.1, 1);
    CHECK(split.validation.size() == 1);
    CHECK(split.training.size() == 9);
}

TEST_CASE("an explicit split holds out exactly the given rows", "[nn][chain]") {
    const DataSplit split = *explicit_split(6, {0, 3});
    CHECK(split.training == std::vector<long>{1, 2, 4, 5});
    CHECK(split.validation == std::vector<long>{0, 3});
    CHECK(explicit_split(6, {}).error().message ==
          "split of 6 motions with 0 held out: valid is at least one motion for training and one "
          "for validation");
    CHECK(explicit_split(3, {0, 1, 2}).error().message.find("valid is at least one") !=
          std::string::npos);
    CHECK(explicit_split(6, {3, 3}).error().message ==
          "validation row 3 at position 1 is out of order or range: valid rows are sorted, "
          "unique, 0 to 5");
    CHECK(explicit_split(6, {6}).error().message.find("validation row 6") == 0);

    const ChainDataset d = *make_chain_dataset(test::synthetic_motions(10, 2));
    TrainParams p = quick_params(1);
    p.hidden_dims = {8};
    DataSplit bad = *explicit_split(10, {2, 5});
    bad.training.pop_back();
    CHECK_FALSE(start_chain_training(d, p, "x", bad).ok());
    const ChainTrainingState s = *start_chain_training(d, p, "x", *explicit_split(10, {2, 5}));
    CHECK(s.dataset.validation_motions == 2);
    CHECK(s.dataset.training_motions == 8);
    CHECK(training_split(s.dataset, s.params).training ==
          std::vector<long>{0, 1, 3, 4, 6, 7, 8, 9});
}
