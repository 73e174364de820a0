#include "exporters/dataset_folder.hpp"

#include <iomanip>
#include <sstream>

#include "core/skeleton.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/npy_file.hpp"
#include "exporters/staged_folder.hpp"

namespace reachdb {

namespace {
using nlohmann::json;

std::string hex(std::uint64_t v) {
    std::ostringstream out;
    out << "0x" << std::hex << std::setw(16) << std::setfill('0') << v;
    return out.str();
}

// The 91 pose columns: root position (world, metres), then each joint's
// local quaternion w, x, y, z (core/pose.hpp).
json pose_columns() {
    json c = {"root_x_m", "root_y_m", "root_z_m"};
    for (std::string_view joint : kJointNames)
        for (const char* part : {"w", "x", "y", "z"}) c.push_back(std::string(joint) + "_" + part);
    return c;
}

// The 9 reach parameters in pack_network_input's order.
json condition_columns() {
    return {"height_m",   "velocity_mps", "goal_x_m",   "goal_y_m",  "goal_z_m",
            "goal_rot_w", "goal_rot_x",   "goal_rot_y", "goal_rot_z"};
}

json array_entry(const std::string& file, const char* dtype, std::vector<long> shape,
                 const std::string& what) {
    return {{"file", file}, {"dtype", dtype}, {"shape", shape}, {"what", what}};
}

std::vector<std::int64_t> as_int64(const std::vector<long>& rows) {
    return {rows.begin(), rows.end()};
}

// Per network a row of each normaliser: #networks by dims.
std::vector<float> stacked(const std::vector<nn::Normalizer>& norms, bool means) {
    std::vector<float> out;
    for (const nn::Normalizer& n : norms) {
        const nn::RowVector& v = means ? n.mean : n.stddev;
        out.insert(out.end(), v.data(), v.data() + v.size());
    }
    return out;
}

struct NpyFile {
    std::string name, bytes;
};
}  // namespace

json dataset_header(const DatasetFolder& f) {
    const nn::ChainDataset& d = *f.dataset;
    const long n = d.size(), t = long(f.split.training.size()), v = long(f.split.validation.size());
    json input_columns = pose_columns();
    for (const auto& c : condition_columns()) input_columns.push_back(c);
    return {
        {"format", "reachdb-chain-dataset"},
        {"version", kDatasetFolderVersion},
        {"motions", n},
        {"training_motions", t},
        {"validation_motions", v},
        {"dataset_hash", hex(nn::dataset_hash(d))},
        {"label", f.label},
        {"recipe",
         {{"inputs", nn::training_inputs_name(f.recipe.inputs)},
          {"outputs", nn::training_outputs_name(f.recipe.outputs)},
          {"goal_input", nn::goal_input_name(f.recipe.goal_input)}}},
        {"keyframes", kKeyframeCount},
        {"networks", kNetworkCount},
        {"arrays",
         {{"keyframes", array_entry("keyframes.npy", "float32", {n, kKeyframeCount, kPoseDims},
                                    "per motion its 11 keyframes, each pose_columns")},
          {"conditions", array_entry("conditions.npy", "float32", {n, nn::kConditionDims},
                                     "per motion its reach parameters, condition_columns")},
          {"motion_ids", array_entry("motion_ids.npy", "int64", {n}, "the library's motion id")},
          {"training_rows",
           array_entry("training_rows.npy", "int64", {t}, "rows trained on, ascending")},
          {"validation_rows", array_entry("validation_rows.npy", "int64", {v},
                                          "rows held out by the library, ascending")},
          {"input_mean", array_entry("input_mean.npy", "float32", {kNetworkCount, kInputDims},
                                     "per network the mean of its inputs")},
          {"input_scale", array_entry("input_scale.npy", "float32", {kNetworkCount, kInputDims},
                                      "per network the deviation its inputs are divided by")},
          {"target_mean", array_entry("target_mean.npy", "float32", {kNetworkCount, kPoseDims},
                                      "per network the mean of its targets")},
          {"target_scale", array_entry("target_scale.npy", "float32", {kNetworkCount, kPoseDims},
                                       "per network the deviation its targets are divided by")}}},
        {"pose_columns", pose_columns()},
        {"condition_columns", condition_columns()},
        {"input_columns", input_columns},
        {"network_set",
         "network i (0-9): input keyframes[:, i] (or, for chained inputs, the pose networks 0..i-1 "
         "predict) then conditions, the goal minus the input pose's palm for goal_input palm; "
         "target keyframes[:, i + 1], minus the input pose for outputs change"},
        {"normalisation",
         {{"rule",
           "normalised = (x - mean) * (1 / scale); mean and population deviation of the "
           "training rows accumulated in float64, scale = max(deviation, floor)"},
          {"floor", nn::kMinStandardDeviation},
          {"unknown",
           "a NaN row depends on the trained predecessors (chained inputs): fit it on the "
           "training rows' chained inputs by the same rule"}}},
    };
}

Status write_dataset_folder(const std::filesystem::path& destination, const DatasetFolder& f,
                            bool replace) {
    const nn::ChainDataset& d = *f.dataset;
    const nn::DataNormalizers norms = nn::data_normalizers(d, f.split, f.recipe);
    const long n = d.size();
    const auto floats = [](const nn::MatrixRM& m) {
        return std::span<const float>(m.data(), std::size_t(m.size()));
    };
    const std::vector<std::int64_t> training = as_int64(f.split.training),
                                    validation = as_int64(f.split.validation);
    const std::vector<float> in_mean = stacked(norms.inputs, true),
                             in_scale = stacked(norms.inputs, false),
                             out_mean = stacked(norms.targets, true),
                             out_scale = stacked(norms.targets, false);
    const long nets = kNetworkCount;
    const std::vector<NpyFile> files = {
        {"keyframes.npy", encode_npy(floats(d.keyframes), {n, kKeyframeCount, kPoseDims})},
        {"conditions.npy", encode_npy(floats(d.conditions), {n, nn::kConditionDims})},
        {"motion_ids.npy", encode_npy(f.motion_ids, {long(f.motion_ids.size())})},
        {"training_rows.npy", encode_npy(training, {long(training.size())})},
        {"validation_rows.npy", encode_npy(validation, {long(validation.size())})},
        {"input_mean.npy", encode_npy(in_mean, {nets, kInputDims})},
        {"input_scale.npy", encode_npy(in_scale, {nets, kInputDims})},
        {"target_mean.npy", encode_npy(out_mean, {nets, kPoseDims})},
        {"target_scale.npy", encode_npy(out_scale, {nets, kPoseDims})},
    };
    json header = dataset_header(f);
    header.update(f.source);

    REACHDB_ASSIGN_OR_RETURN(auto folder, StagedFolder::create(destination));
    std::vector<std::string> names;
    for (const NpyFile& file : files) {
        REACHDB_TRY(write_file_atomic(folder.staging() / file.name, file.bytes));
        names.push_back(file.name);
    }
    REACHDB_TRY(
        write_file_atomic(folder.staging() / kDatasetHeaderName,
                          header.dump(2, ' ', false, json::error_handler_t::replace) + "\n"));
    names.push_back(kDatasetHeaderName);  // last: it vouches for the arrays
    return folder.publish(names, replace);
}

}  // namespace reachdb
