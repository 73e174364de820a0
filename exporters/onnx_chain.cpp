#include "exporters/onnx_chain.hpp"

#include <array>
#include <cstdint>

#include "core/nn/hand_loss.hpp"
#include "core/text.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/onnx_graph.hpp"

namespace reachdb {

namespace {
using Ints = std::vector<std::int64_t>;

// As run_chain's renormalisation (network_chain.cpp): a shorter quaternion is the identity.
constexpr float kMinQuaternionNorm = 1e-6f;
// Any valid height: the hand chain's offsets are this skeleton's divided by
// it, since make_skeleton scales every offset by the height.
constexpr double kReferenceHeightM = 1.75;

template <class EigenDense>
std::span<const float> values_of(const EigenDense& m) {  // row-major storage
    return {m.data(), std::size_t(m.size())};
}

OnnxIntAttribute attr(std::string name, std::int64_t value) { return {std::move(name), {value}}; }
OnnxIntAttribute axes(Ints values) { return {"axes", std::move(values), true}; }

// The constants every network's part of the graph shares.
struct Shared {
    // One-element int64 tensors: Slice bounds and axes, Unsqueeze axes.
    std::string zero, one, two, three, pose_dims, minus_one, minus_two;
    std::string vec3_shape;                     // batch x 3
    std::string quats_shape, quats_flat_shape;  // batch x 22 x 4, batch x 88
    std::string identity_quat;                  // 1 0 0 0
    std::string min_norm, zero_float;           // scalars
    std::string hand_quat_columns;  // 8 x 4: the pose columns of the hand chain's quaternions
    std::string outer_shape, rotation_shape;  // batch x 8 x 16, batch x 8 x 3 x 3
    std::string outer_to_rotation;            // 16 x 9
    std::string palm_ls;                      // 3 x 1: the palm from RightHand for a height of 1 m
    std::string goal_pads;  // Pad of the palm (batch x 3) to the request's goal columns
    std::array<std::string, nn::kHandChainLength> joint_index;  // scalar k
    // [k], k > 0: joint k of the hand chain from joint k - 1 for a height of 1 m, 3 x 1.
    std::array<std::string, nn::kHandChainLength> offset_ls;
};

Shared add_shared(OnnxGraphBuilder& g) {
    Shared s;
    const auto one = [&](std::string_view name, std::int64_t v) {
        return g.int64s(name, std::span<const std::int64_t>(&v, 1));
    };
    s.zero = one("zero", 0), s.one = one("one", 1), s.two = one("two", 2);
    s.three = one("three", 3), s.pose_dims = one("pose_dims", kPoseDims);
    s.minus_one = one("minus_one", -1), s.minus_two = one("minus_two", -2);
    s.vec3_shape = g.int64s("vec3_shape", Ints{-1, 3});
    s.quats_shape = g.int64s("quats_shape", Ints{-1, kJointCount, 4});
    s.quats_flat_shape = g.int64s("quats_flat_shape", Ints{-1, 4 * kJointCount});
    const std::array<float, 4> identity = {1, 0, 0, 0};
    s.identity_quat = g.floats("identity_quat", identity, {4});
    s.min_norm = g.floats("min_quat_norm", std::span(&kMinQuaternionNorm, 1), {});
    s.zero_float = g.floats("zero_float", std::array<float, 1>{0}, {});

    Ints columns;
    for (int joint : nn::kHandChain)
        for (int c = 0; c < 4; ++c) columns.push_back(joint_quat_index(joint) + c);
    const Ints column_dims = {nn::kHandChainLength, 4};
    s.hand_quat_columns = g.int64s("hand_quat_columns", columns, column_dims);
    s.outer_shape = g.int64s("outer_shape", Ints{-1, nn::kHandChainLength, 16});
    s.rotation_shape = g.int64s("rotation_shape", Ints{-1, nn::kHandChainLength, 3, 3});
    // The rotation matrix of q = (w, x, y, z) as a linear map of q q^T, divided
    // by |q|^2 later: the matrix of q / |q|, as pose_palm_ws normalises.
    std::array<float, 16 * 9> m{};
    const auto term = [&m](int row, int col, int a, int b, float k) {
        m[std::size_t((a * 4 + b) * 9 + row * 3 + col)] += k;
    };
    constexpr int w = 0, x = 1, y = 2, z = 3;
    term(0, 0, w, w, 1), term(0, 0, x, x, 1), term(0, 0, y, y, -1), term(0, 0, z, z, -1);
    term(1, 1, w, w, 1), term(1, 1, x, x, -1), term(1, 1, y, y, 1), term(1, 1, z, z, -1);
    term(2, 2, w, w, 1), term(2, 2, x, x, -1), term(2, 2, y, y, -1), term(2, 2, z, z, 1);
    const auto twice = [&term](int row, int col, int a, int b, float k) {  // 2 k a b
        term(row, col, a, b, k), term(row, col, b, a, k);
    };
    twice(0, 1, x, y, 1), twice(0, 1, w, z, -1), twice(0, 2, x, z, 1), twice(0, 2, w, y, 1);
    twice(1, 0, x, y, 1), twice(1, 0, w, z, 1), twice(1, 2, y, z, 1), twice(1, 2, w, x, -1);
    twice(2, 0, x, z, 1), twice(2, 0, w, y, -1), twice(2, 1, y, z, 1), twice(2, 1, w, x, 1);
    s.outer_to_rotation = g.floats("outer_to_rotation", m, {16, 9});

    const Skeleton sk = *make_skeleton(kReferenceHeightM);
    const auto per_metre = [](const Vec3& v) {
        return std::array<float, 3>{float(v.x() / kReferenceHeightM),
                                    float(v.y() / kReferenceHeightM),
                                    float(v.z() / kReferenceHeightM)};
    };
    s.palm_ls = g.floats("palm_ls_per_m", per_metre(sk.end_site_ls[kRightHand]), {3, 1});
    for (int k = 0; k < nn::kHandChainLength; ++k) {
        const std::int64_t index = k;
        s.joint_index[std::size_t(k)] =
            g.int64s(cat("hand_joint_", k), std::span(&index, 1), std::span<const std::int64_t>{});
        if (k > 0)
            s.offset_ls[std::size_t(k)] =
                g.floats(cat("offset_ls_per_m_", k),
                         per_metre(sk.offset_ls[nn::kHandChain[std::size_t(k)]]), {3, 1});
    }
    // The palm (batch x 3) padded to the request's columns 2..4, the goal's.
    s.goal_pads = g.int64s("goal_pads", Ints{0, kInputGoalPosIndex - kPoseDims, 0,
                                             kInputDims - kInputGoalPosIndex - 3});
    return s;
}

// The palm centre of raw poses (batch x 91) for heights (batch x 1), world
// space, metres, as pose_palm_ws: root + R0 (o1 + R1 (o2 + ... R6 (o7 + R7
// palm))), every offset the unit-height one times the height.
std::string palm_ws(OnnxGraphBuilder& g, const Shared& s, const std::string& pose,
                    const std::string& height) {
    const std::string q = g.node("Gather", {pose, s.hand_quat_columns}, "hand_quats",
                                 {attr("axis", 1)});  // batch x 8 x 4
    const std::string column = g.node("Unsqueeze", {q, s.minus_one}, "q_column");
    const std::string row = g.node("Unsqueeze", {q, s.minus_two}, "q_row");
    const std::string outer =
        g.node("Reshape", {g.node("Mul", {column, row}, "q_outer"), s.outer_shape},
               "q_outer_flat");  // batch x 8 x 16
    const std::string norm2 =
        g.node("ReduceSumSquare", {q}, "q_norm2", {axes({2}), attr("keepdims", 1)});
    const std::string rotations = g.node(
        "Reshape",
        {g.node("Div", {g.node("MatMul", {outer, s.outer_to_rotation}, "r_flat"), norm2}, "r_unit"),
         s.rotation_shape},
        "rotations");  // batch x 8 x 3 x 3
    const auto rotation = [&](int k) {
        return g.node("Gather", {rotations, s.joint_index[std::size_t(k)]}, cat("r", k),
                      {attr("axis", 1)});  // batch x 3 x 3
    };
    std::string v = s.palm_ls;
    for (int k = nn::kHandChainLength - 1; k >= 1; --k)
        v = g.node("Add", {s.offset_ls[std::size_t(k)], g.node("MatMul", {rotation(k), v}, "rv")},
                   "v");
    const std::string arm =
        g.node("Reshape", {g.node("MatMul", {rotation(0), v}, "rv"), s.vec3_shape}, "arm_per_m");
    const std::string root = g.node("Slice", {pose, s.zero, s.three, s.one}, "root");
    return g.node("Add", {root, g.node("Mul", {arm, height}, "arm")}, "palm");
}

// Every quaternion of raw poses (batch x 91) made unit with w >= 0, the
// identity where its norm is below kMinQuaternionNorm (or NaN): run_chain's
// renormalize_quaternions.
std::string unit_quaternions(OnnxGraphBuilder& g, const Shared& s, const std::string& pose) {
    const std::string root = g.node("Slice", {pose, s.zero, s.three, s.one}, "root");
    const std::string q = g.node(
        "Reshape", {g.node("Slice", {pose, s.three, s.pose_dims, s.one}, "quats"), s.quats_shape},
        "quats");  // batch x 22 x 4
    const std::string norm = g.node("ReduceL2", {q}, "norm", {axes({2}), attr("keepdims", 1)});
    const std::string w = g.node("Slice", {q, s.zero, s.one, s.two}, "w");
    const std::string signed_norm = g.node(
        "Where",
        {g.node("Less", {w, s.zero_float}, "negative"), g.node("Neg", {norm}, "minus_norm"), norm},
        "signed_norm");
    const std::string unit = g.node("Where",
                                    {g.node("GreaterOrEqual", {norm, s.min_norm}, "long_enough"),
                                     g.node("Div", {q, signed_norm}, "unit"), s.identity_quat},
                                    "unit_or_identity");
    return g.node("Concat", {root, g.node("Reshape", {unit, s.quats_flat_shape}, "quats_flat")},
                  "keyframe", {attr("axis", 1)});
}

std::string network(OnnxGraphBuilder& g, const Shared& s, const nn::NetworkModel& net, int index,
                    const nn::TrainParams& recipe, const std::string& previous,
                    const std::string& request, const std::string& height) {
    const std::string prefix = cat("net", index, "_");
    std::string condition = request;
    if (recipe.goal_input == nn::GoalInput::kFromPalm)
        condition = g.node(
            "Sub",
            {request, g.node("Pad", {palm_ws(g, s, previous, height), s.goal_pads}, "palm_padded")},
            "goal_from_palm");
    // As run_chain: (x - mean) * (1 / stddev), the inverse taken in float.
    const nn::RowVector inv = net.input_norm.stddev.cwiseInverse();
    std::string x = g.node("Concat", {previous, condition}, "input", {attr("axis", 1)});
    x = g.node(
        "Mul",
        {g.node("Sub",
                {x, g.floats(prefix + "input_mean", values_of(net.input_norm.mean), {kInputDims})},
                "centred"),
         g.floats(prefix + "input_inv_stddev", values_of(inv), {kInputDims})},
        "normalised");
    const std::size_t layers = net.mlp.layers.size();
    for (std::size_t l = 0; l < layers; ++l) {
        const nn::Layer& layer = net.mlp.layers[l];
        const nn::MatrixRM weights = layer.float_weights();  // ONNX's MatMul takes float
        const std::string w =
            g.floats(cat(prefix, "w", l), values_of(weights), {weights.rows(), weights.cols()});
        const std::string b =
            g.floats(cat(prefix, "b", l), values_of(layer.bias), {layer.bias.size()});
        x = g.node("Add", {g.node("MatMul", {x, w}, "xw"), b}, "z");
        if (l + 1 < layers) x = g.node("Elu", {x}, "elu");  // alpha 1, the default
    }
    x = g.node("Add",
               {g.node("Mul",
                       {x, g.floats(prefix + "output_stddev", values_of(net.output_norm.stddev),
                                    {kPoseDims})},
                       "scaled"),
                g.floats(prefix + "output_mean", values_of(net.output_norm.mean), {kPoseDims})},
               "raw");
    if (recipe.outputs == nn::TrainingOutputs::kChange) x = g.node("Add", {x, previous}, "changed");
    return unit_quaternions(g, s, x);
}
}  // namespace

Result<std::string> encode_onnx_chain(const nn::NetworkChain& chain) {
    REACHDB_TRY(chain.validate_shape());
    onnx::ModelProto model;
    model.set_ir_version(onnx::IR_VERSION_2020_5_8);  // 7, opset 13's
    model.set_producer_name("reachdb");
    model.set_doc_string(
        "reachdb's chain of ten keyframe networks: request (height_m, velocity_mps, goal xyz m, "
        "goal rotation wxyz) and start pose (91) in, keyframes 1 to 10 (10 x 91) out; "
        "docs/onnx.md");
    onnx::OperatorSetIdProto& opset = *model.add_opset_import();
    opset.set_domain("");
    opset.set_version(kOnnxOpset);
    const auto meta = [&model](std::string key, std::string value) {
        onnx::StringStringEntryProto& e = *model.add_metadata_props();
        e.set_key(std::move(key));
        e.set_value(std::move(value));
    };
    meta("outputs", nn::training_outputs_name(chain.params.outputs));
    meta("goal_input", nn::goal_input_name(chain.params.goal_input));
    meta("stored_weights", std::string(nn::weight_precision_name(chain.weights)));

    onnx::GraphProto& graph = *model.mutable_graph();
    graph.set_name("reachdb_chain");
    OnnxGraphBuilder g(graph);
    const std::string request = g.input("request", {-1, nn::kConditionDims});
    const std::string start = g.input("start_pose", {-1, kPoseDims});
    const Shared s = add_shared(g);
    const std::string height =
        g.node("Slice", {request, s.zero, s.one, s.one}, "height");  // batch x 1
    std::string previous = start;
    std::vector<std::string> keyframes;
    for (int i = 0; i < kNetworkCount; ++i) {
        previous = network(g, s, chain.networks[std::size_t(i)], i, chain.params, previous, request,
                           height);
        keyframes.push_back(g.node("Unsqueeze", {previous, s.one}, "kf"));
    }
    g.output(g.node("Concat", keyframes, "keyframes", {attr("axis", 1)}), "keyframes",
             {-1, kNetworkCount, kPoseDims});
    std::string bytes;
    if (!model.SerializeToString(&bytes))
        return Error{cat("the ONNX graph of ", graph.node_size(), " nodes did not serialise")};
    return bytes;
}

Status write_onnx_chain(const std::filesystem::path& path, const nn::NetworkChain& chain) {
    REACHDB_ASSIGN_OR_RETURN(auto bytes, encode_onnx_chain(chain));
    return write_file_atomic(path, bytes);
}

}  // namespace reachdb
