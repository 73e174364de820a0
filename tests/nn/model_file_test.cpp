#include "exporters/model_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/nn/chain_evaluation.hpp"
#include "core/text.hpp"
#include "tests/nn/synthetic_motions.hpp"

using namespace reachdb;
using namespace reachdb::nn;

namespace {
const NetworkChain& small_chain() {
    static const NetworkChain chain = [] {
        const ChainDataset d = *make_chain_dataset(test::synthetic_motions(40, 8));
        TrainParams p;
        p.hidden_dims = {16, 8};
        p.epochs = 1;
        ChainTrainingState s = *start_chain_training(d, p, "synthetic 40, seed 8");
        REQUIRE(train_chain(d, s, {}).ok());
        return *finish_chain(s);
    }();
    return chain;
}

std::filesystem::path temp_path(const std::string& name) {
    return std::filesystem::temp_directory_path() /
           ("reachdb_nn_test_" + std::to_string(::getpid()) + "_" + name);
}

std::string message_of(std::string_view bytes) {
    auto r = decode_model(bytes, "m.rnn");
    return r.ok() ? "" : r.error().message;
}

ErrorKind kind_of(std::string_view bytes) {
    auto r = decode_model(bytes, "m.rnn");
    REQUIRE_FALSE(r.ok());
    return r.error().kind;
}

// Rewrite the checksum so a deliberate edit passes the integrity check.
void fix_checksum(std::string& bytes) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (std::size_t i = 0; i + 8 < bytes.size(); ++i)
        h = (h ^ static_cast<unsigned char>(bytes[i])) * 0x100000001b3ull;
    std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
}
}  // namespace

TEST_CASE("a model saved and loaded gives the same outputs bit for bit", "[nn][model_file]") {
    const NetworkChain& chain = small_chain();
    const auto path = temp_path("model.rnn");
    REQUIRE(save_model(path, chain).ok());
    const auto loaded = load_model(path);
    std::filesystem::remove(path);
    REQUIRE(loaded.ok());
    CHECK(loaded->dataset.label == "synthetic 40, seed 8");
    CHECK(loaded->dataset.hash == chain.dataset.hash);
    CHECK(loaded->params.hidden_dims == std::vector<int>{16, 8});
    CHECK(loaded->metrics[4].validation_loss == chain.metrics[4].validation_loss);
    CHECK(encode_model(*loaded) == encode_model(chain));

    const ChainDataset d = *make_chain_dataset(test::synthetic_motions(5, 9));
    MatrixRM a, b;
    run_chain(chain, d.keyframes.leftCols(kPoseDims), d.conditions, a);
    run_chain(*loaded, d.keyframes.leftCols(kPoseDims), d.conditions, b);
    CHECK(a == b);
}

TEST_CASE("corrupt, truncated and mismatched model files are refused", "[nn][model_file]") {
    const std::string good = encode_model(small_chain());
    REQUIRE(message_of(good).empty());

    std::string flipped = good;
    flipped[good.size() / 2] ^= 0x10;
    CHECK(message_of(flipped) == "m.rnn: is corrupt (checksum mismatch)");
    CHECK(kind_of(flipped) == ErrorKind::kCorrupt);

    CHECK(message_of(good.substr(0, good.size() - 100)).find("m.rnn: is truncated") == 0);
    CHECK(
        message_of(good.substr(0, 5)).find("m.rnn: is truncated or not a reachdb network model") ==
        0);
    CHECK(message_of(good + "x") == "m.rnn: has 1 bytes after the checksum");

    std::string magic = good;
    magic[0] = 'X';
    CHECK(message_of(magic) == "m.rnn: is not a reachdb network model (bad magic number)");
    CHECK(kind_of(magic) == ErrorKind::kCorrupt);
    CHECK(kind_of(good.substr(0, good.size() - 100)) == ErrorKind::kCorrupt);

    std::string reserved = good;
    reserved[15] = char(0xa7);  // found by libFuzzer: decoded, then encoded with a 0 there
    fix_checksum(reserved);
    CHECK(message_of(reserved) ==
          cat("m.rnn: has ", 0xa7u << 24, " in the reserved header field: valid is 0"));

    std::string version = good;
    version[8] = 9;
    fix_checksum(version);
    CHECK(message_of(version) == cat("m.rnn: is network model file version 9: this build reads "
                                     "versions 1 to ",
                                     kModelFileVersion));
    CHECK(kind_of(version) == ErrorKind::kUnsupported);  // a newer build may read it

    // A chain of 9 networks is well-formed but not what this build runs.
    NetworkChain nine = small_chain();
    nine.networks.pop_back();
    nine.metrics.pop_back();
    CHECK(message_of(encode_model(nine)) ==
          "m.rnn: is a chain of 9 networks of 100 -> 91: this build uses 10 of 100 -> 91");

    // Weights that disagree with the stored configuration.
    NetworkChain wide = small_chain();
    wide.params.hidden_dims = {16, 9};
    CHECK(message_of(encode_model(wide)).find("not matching its configuration") !=
          std::string::npos);

    ChainTrainingState state;
    state.current = 0;
    CHECK(message_of(encode_checkpoint(state)) ==
          "m.rnn: is a reachdb network training checkpoint, not a network model");
    const auto missing = load_model(temp_path("missing.rnn"));
    REQUIRE_FALSE(missing.ok());
    CHECK(missing.error().message.find("cannot open") == 0);
    CHECK(missing.error().kind == ErrorKind::kIo);
    // Not a model at all (a BVH header): the reader says corrupt, not I/O.
    const auto text = temp_path("text.rnn");
    std::ofstream(text) << "HIERARCHY\nROOT Hips\n";
    const auto wrong = load_model(text);
    std::filesystem::remove(text);
    REQUIRE_FALSE(wrong.ok());
    CHECK(wrong.error().kind == ErrorKind::kCorrupt);
}

TEST_CASE("checkpoints round-trip and refuse damage", "[nn][model_file]") {
    const ChainDataset d = *make_chain_dataset(test::synthetic_motions(30, 2));
    TrainParams p;
    p.hidden_dims = {8, 8};
    p.epochs = 2;
    p.optimizer.kind = OptimizerKind::kAdam;
    ChainTrainingState s = *start_chain_training(d, p, "cp");
    REQUIRE(train_chain(d, s, [](const ChainProgress&) { return false; }).ok());
    const std::string bytes = encode_checkpoint(s);
    const auto back = decode_checkpoint(bytes, "c.ckpt");
    REQUIRE(back.ok());
    CHECK(encode_checkpoint(*back) == bytes);
    CHECK(back->networks[0].optimizer.second.layers.size() == 3);
    CHECK(decode_checkpoint(bytes.substr(0, bytes.size() - 1), "c.ckpt")
              .error()
              .message.find("truncated") != std::string::npos);
    CHECK(decode_checkpoint(encode_model(small_chain()), "c.ckpt").error().message ==
          "c.ckpt: is a reachdb network model, not a training checkpoint");
}

TEST_CASE("damaged model files never crash the reader", "[nn][model_file]") {
    // Byte edits with the checksum rewritten reach the parser itself; every
    // outcome must be a clean load or an error (run under REACHDB_SANITIZE).
    const std::string good = encode_model(small_chain());
    Rng rng(31);
    int refused = 0;
    for (int trial = 0; trial < 300; ++trial) {
        std::string bytes = good;
        const int edits = 1 + int(rng.below(4));
        for (int e = 0; e < edits; ++e) {
            // Mostly the header and the configuration, where counts live.
            const std::size_t at =
                rng.uniform() < 0.7 ? 8 + rng.below(400) : rng.below(bytes.size() - 8);
            bytes[at] = char(rng.below(256));
        }
        if (trial % 3 == 0) bytes.resize(std::size_t(rng.below(bytes.size())) + 8);
        fix_checksum(bytes);
        const auto r = decode_model(bytes, "fuzz");
        if (!r.ok()) {
            ++refused;
            CHECK(r.error().message.find("fuzz: ") == 0);
        }
    }
    // Not a bar on the format, a check that the edits reach the parser's
    // refusals at all (about half of them do).
    CHECK(refused > 100);
}

TEST_CASE("a given split is stored with the model; version 1 files still load",
          "[nn][model_file]") {
    const ChainDataset d = *make_chain_dataset(test::synthetic_motions(20, 5));
    TrainParams p;
    p.hidden_dims = {8, 8};
    p.epochs = 1;
    const DataSplit split = *explicit_split(d.size(), {1, 4, 9});
    ChainTrainingState s = *start_chain_training(d, p, "given split", split);
    REQUIRE(train_chain(d, s, {}).ok());
    const NetworkChain chain = *finish_chain(s);
    const auto loaded = decode_model(encode_model(chain), "m.rnn");
    REQUIRE(loaded.ok());
    CHECK(loaded->dataset.validation_rows == std::vector<long>{1, 4, 9});
    CHECK(*validation_rows(*loaded, d) == std::vector<long>{1, 4, 9});
    const auto ckpt = decode_checkpoint(encode_checkpoint(s), "c.ckpt");
    REQUIRE(ckpt.ok());
    CHECK(ckpt->dataset.validation_rows == std::vector<long>{1, 4, 9});

    // Older versions are the current one without the fields added since: v4
    // has no hand loss from (u32 after the hand loss weights), v3 no training
    // outputs, goal input and hand loss weights (u32, u32, f64, f64 after the
    // training inputs), v2 no training inputs (u32 after the input dropout
    // rate), v1 neither the row count after the label (a seeded split).
    // (Files before version 3 were trained on ground-truth inputs, before
    // version 4 on whole poses and the pose MSE.)
    NetworkChain teacher_forced = small_chain();
    teacher_forced.params.inputs = TrainingInputs::kGroundTruth;
    teacher_forced.params.hand_loss.from = HandLossFrom::kSpine;
    const std::string v6 = encode_model(teacher_forced);
    // v5 has no weight precision (u32 after the dataset): where float16
    // differs first, after the 24-byte header (its sizes and checksum differ too).
    NetworkChain halves = teacher_forced;
    round_weights(halves, WeightPrecision::kFloat16);
    const std::string v6_halves = encode_model(halves);
    const std::size_t precision_at = std::size_t(
        std::mismatch(v6.begin() + 24, v6.end(), v6_halves.begin() + 24).first - v6.begin());
    constexpr std::size_t kInputsAt = 24 + 12 + 12 + 16;  // header, dims, hidden widths, 4 params
    constexpr std::size_t kOutputsAt = kInputsAt + 4, kOutputsBytes = 4 + 4 + 8 + 8;
    std::uint32_t inputs = 1;
    std::memcpy(&inputs, v6.data() + kInputsAt, 4);
    REQUIRE(inputs == std::uint32_t(TrainingInputs::kGroundTruth));
    const auto older = [](std::string bytes, std::size_t at, std::size_t count,
                          std::uint8_t version) {
        bytes.erase(at, count);
        bytes[8] = char(version);
        std::uint64_t payload = 0;
        std::memcpy(&payload, bytes.data() + 16, 8);
        payload -= count;
        std::memcpy(bytes.data() + 16, &payload, 8);
        fix_checksum(bytes);
        return bytes;
    };
    const std::string v5 = older(v6, precision_at, 4, 5);
    const auto old5 = decode_model(v5, "v5.rnn");
    REQUIRE(old5.ok());
    CHECK(old5->weights == WeightPrecision::kFloat32);
    CHECK(encode_model(*old5) == v6);
    const std::string v4 = older(v5, kOutputsAt + kOutputsBytes, 4, 4);
    const auto old4 = decode_model(v4, "v4.rnn");
    REQUIRE(old4.ok());
    CHECK(old4->params.hand_loss.from == HandLossFrom::kRoot);
    teacher_forced.params.hand_loss.from = HandLossFrom::kRoot;
    const std::string current = encode_model(teacher_forced);
    CHECK(encode_model(*old4) == current);

    const std::string v3 = older(v4, kOutputsAt, kOutputsBytes, 3);
    const auto old3 = decode_model(v3, "v3.rnn");
    REQUIRE(old3.ok());
    CHECK(old3->params.outputs == TrainingOutputs::kPose);
    CHECK(old3->params.goal_input == GoalInput::kWorld);
    CHECK_FALSE(old3->params.hand_loss.enabled());
    CHECK(encode_model(*old3) == current);

    const std::string v2 = older(v3, kInputsAt, 4, 2);
    const auto old2 = decode_model(v2, "v2.rnn");
    REQUIRE(old2.ok());
    CHECK(old2->params.inputs == TrainingInputs::kGroundTruth);
    CHECK(encode_model(*old2) == current);

    const std::string label = "synthetic 40, seed 8";
    const std::size_t at = v2.find(label) + label.size();
    std::uint32_t rows = 1;
    std::memcpy(&rows, v2.data() + at, 4);
    REQUIRE(rows == 0);
    const auto old = decode_model(older(v2, at, 4, 1), "v1.rnn");
    REQUIRE(old.ok());
    CHECK(old->dataset.validation_rows.empty());
    CHECK(encode_model(*old) == current);
}

TEST_CASE("a float16 model file holds the float16-rounded chain, in about half the bytes",
          "[nn][model_file]") {
    const NetworkChain c = small_chain();
    NetworkChain h = c;
    round_weights(h, WeightPrecision::kFloat16);
    const std::string full = encode_model(c), half = encode_model(h);
    long weights = 0;
    for (const NetworkModel& m : c.networks)
        for (const Layer& l : m.mlp.layers) weights += l.weights.size();
    CHECK(full.size() - half.size() == std::size_t(weights) * 2);
    const auto loaded = decode_model(half, "h.rdbn");
    REQUIRE(loaded.ok());
    CHECK(loaded->weights == WeightPrecision::kFloat16);
    bool changed = false;
    for (std::size_t i = 0; i < c.networks.size(); ++i)
        for (std::size_t l = 0; l < c.networks[i].mlp.layers.size(); ++l) {
            const Layer& layer = loaded->networks[i].mlp.layers[l];
            // Held as float16 where the build's products read them (mlp.hpp).
            CHECK((layer.halves.size() > 0) == kFloat16Products);
            CHECK((layer.weights.size() == 0) == kFloat16Products);  // one copy, not both
            const MatrixRM got = layer.float_weights();
            CHECK(got == h.networks[i].mlp.layers[l].float_weights());  // to the bit
            changed = changed || got != c.networks[i].mlp.layers[l].weights;
            CHECK((got - c.networks[i].mlp.layers[l].weights).cwiseAbs().maxCoeff() <=
                  c.networks[i].mlp.layers[l].weights.cwiseAbs().maxCoeff() / 1024);
        }
    CHECK(changed);  // the rounding happened
    CHECK(encode_model(*loaded) == half);
    CHECK(parse_weight_precision("bfloat16").error().message ==
          "weight precision 'bfloat16': valid is float32 or float16");
}

TEST_CASE("the model file keeps the recipe: training outputs and hand loss weights",
          "[nn][model_file]") {
    NetworkChain c = small_chain();
    c.params.outputs = TrainingOutputs::kChange;
    c.params.goal_input = GoalInput::kFromPalm;
    c.params.hand_loss = {0.5, 2, HandLossFrom::kPelvis, 3};
    const auto loaded = decode_model(encode_model(c), "m.rnn");
    REQUIRE(loaded.ok());
    CHECK(loaded->params.outputs == TrainingOutputs::kChange);
    CHECK(loaded->params.goal_input == GoalInput::kFromPalm);
    CHECK(loaded->params.hand_loss.position_weight == 0.5);
    CHECK(loaded->params.hand_loss.rotation_weight == 2);
    CHECK(loaded->params.hand_loss.from == HandLossFrom::kPelvis);
    CHECK(loaded->params.hand_loss.networks == 3);
    CHECK(recipe_text(loaded->params)
              .find("goal from palm, outputs change, hand loss 0.5,2 from pelvis on the last 3 "
                    "networks") != std::string::npos);
}
