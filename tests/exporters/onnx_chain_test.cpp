// The ONNX graph of a chain read back by libonnx (Debian's libonnx-dev):
// the checker passes, shape inference gives batch x 10 x 91 keyframes, and
// the initialisers hold the chain's float16-rounded weights as float32 of
// the same values. Its numbers against run_chain are checked by a real
// runtime, onnxruntime-node (tests/interop_js/onnx_chain.mjs).
#include "exporters/onnx_chain.hpp"

#include <onnx/checker.h>
#include <onnx/onnx_pb.h>
#include <onnx/shape_inference/implementation.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/nn/mlp.hpp"
#include "core/nn/network_chain.hpp"
#include "core/nn/normalizer.hpp"

using namespace reachdb;

namespace {

nn::NetworkChain tiny_chain() {
    nn::NetworkChain chain;
    const int dims[] = {kInputDims, 12, kPoseDims};
    for (int i = 0; i < kNetworkCount; ++i) {
        chain.networks.push_back({*nn::make_mlp(dims, nn::WeightInit::kHeNormal, std::uint64_t(i)),
                                  nn::identity_normalizer(kInputDims),
                                  nn::identity_normalizer(kPoseDims)});
        chain.metrics.emplace_back();
    }
    chain.params.goal_input = nn::GoalInput::kFromPalm;
    chain.params.outputs = nn::TrainingOutputs::kChange;
    nn::round_weights(chain, nn::WeightPrecision::kFloat16);
    return chain;
}

const onnx::TensorProto* initializer(const onnx::GraphProto& g, const std::string& name) {
    for (const onnx::TensorProto& t : g.initializer())
        if (t.name() == name) return &t;
    return nullptr;
}

}  // namespace

TEST_CASE("the chain's ONNX graph passes the checker and infers its shapes", "[exporters][onnx]") {
    const nn::NetworkChain chain = tiny_chain();
    const auto bytes = encode_onnx_chain(chain);
    REQUIRE(bytes.ok());
    onnx::ModelProto model;
    REQUIRE(model.ParseFromString(*bytes));
    REQUIRE_NOTHROW(onnx::checker::check_model(model));
    REQUIRE(model.opset_import_size() == 1);
    CHECK(model.opset_import(0).version() == kOnnxOpset);

    // Strict: a node whose shapes do not infer throws.
    REQUIRE_NOTHROW(onnx::shape_inference::InferShapes(
        model, onnx::OpSchemaRegistry::Instance(), onnx::ShapeInferenceOptions(true, 1, false)));
    const onnx::GraphProto& g = model.graph();
    REQUIRE(g.output_size() == 1);
    const auto& out = g.output(0).type().tensor_type().shape();
    REQUIRE(out.dim_size() == 3);
    CHECK(out.dim(0).dim_param() == "batch");
    CHECK(out.dim(1).dim_value() == kNetworkCount);
    CHECK(out.dim(2).dim_value() == kPoseDims);
    REQUIRE(g.input_size() == 2);
    CHECK(g.input(0).name() == "request");
    CHECK(g.input(0).type().tensor_type().shape().dim(1).dim_value() == nn::kConditionDims);
    CHECK(g.input(1).name() == "start_pose");
}

TEST_CASE("float16 weights become float32 initialisers of the same values", "[exporters][onnx]") {
    const nn::NetworkChain chain = tiny_chain();
    onnx::ModelProto model;
    REQUIRE(model.ParseFromString(*encode_onnx_chain(chain)));
    for (int i : {0, 9}) {
        const nn::MatrixRM w = chain.networks[std::size_t(i)].mlp.layers[1].float_weights();
        const onnx::TensorProto* t = initializer(model.graph(), "net" + std::to_string(i) + "_w1");
        REQUIRE(t);
        CHECK(t->data_type() == onnx::TensorProto::FLOAT);
        REQUIRE(t->dims_size() == 2);
        CHECK(t->dims(0) == w.rows());
        CHECK(t->dims(1) == w.cols());
        REQUIRE(t->raw_data().size() == std::size_t(w.size()) * sizeof(float));
        CHECK(std::memcmp(t->raw_data().data(), w.data(), t->raw_data().size()) == 0);
        // The stored values are float16's: no low mantissa bits.
        std::uint32_t bits;
        std::memcpy(&bits, w.data(), sizeof bits);
        CHECK((bits & 0x1fffu) == 0);
    }
}

TEST_CASE("a chain of the wrong shape is refused before anything is written", "[exporters][onnx]") {
    nn::NetworkChain chain = tiny_chain();
    chain.networks.pop_back();
    chain.metrics.pop_back();
    const auto path = std::filesystem::temp_directory_path() / "reachdb_onnx_refused.onnx";
    std::filesystem::remove(path);
    const Status s = write_onnx_chain(path, chain);
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().kind == ErrorKind::kInvalidInput);
    CHECK_FALSE(std::filesystem::exists(path));
}
