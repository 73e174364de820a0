#include "db/model_registry.hpp"

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "core/text.hpp"
#include "db/sha256.hpp"

namespace reachdb::db {

namespace {

// JSON has no NaN: metrics not measured are null.
nlohmann::json number_or_null(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string_view init_name(nn::WeightInit init) {
    return init == nn::WeightInit::kGlorotUniform ? "glorot-uniform" : "he-normal";
}

}  // namespace

std::string training_config_json(const nn::NetworkChain& chain) {
    const nn::TrainParams& p = chain.params;
    const nn::OptimizerParams& o = p.optimizer;
    nlohmann::json j = {
        {"hidden", p.hidden_dims},
        {"epochs", p.epochs},
        {"batch", p.batch_size},
        {"dropout", p.dropout_rate},
        {"input_dropout", p.input_dropout_rate},
        {"inputs", nn::training_inputs_name(p.inputs)},
        {"outputs", nn::training_outputs_name(p.outputs)},
        {"goal_input", nn::goal_input_name(p.goal_input)},
        {"hand_loss",
         {{"position_weight", p.hand_loss.position_weight},
          {"rotation_weight", p.hand_loss.rotation_weight},
          {"from", std::string(nn::hand_loss_from_name(p.hand_loss.from))},
          {"networks", p.hand_loss.networks}}},
        {"optimizer", optimizer_name(o.kind)},
        {"learning_rate", o.learning_rate},
        {"schedule", schedule_name(o.schedule)},
        {"init", init_name(p.init)},
        {"patience", p.patience},
        {"validation_fraction", p.validation_fraction},
        {"seed", p.seed},
        {"dataset",
         {{"hash", cat(chain.dataset.hash)},  // text: a u64 does not survive a JSON double
          {"motions", chain.dataset.motions},
          {"training_motions", chain.dataset.training_motions},
          {"validation_motions", chain.dataset.validation_motions},
          {"label", chain.dataset.label}}},
    };
    if (o.kind == nn::OptimizerKind::kMomentum) j["momentum"] = o.momentum;
    return j.dump();
}

std::string validation_metrics_json(const nn::NetworkChain& chain) {
    nlohmann::json networks = nlohmann::json::array();
    for (const nn::NetworkMetrics& m : chain.metrics) {
        networks.push_back({{"train_loss", number_or_null(m.train_loss)},
                            {"validation_loss", number_or_null(m.validation_loss)},
                            {"best_epoch", m.best_epoch},
                            {"epochs_run", m.epochs_run},
                            {"early_stopped", m.early_stopped}});
    }
    return nlohmann::json{{"networks", networks}}.dump();
}

Result<int64_t> register_model(Library& library, const std::filesystem::path& model_path,
                               const nn::NetworkChain& chain, std::string name) {
    std::ifstream in(model_path, std::ios::binary);
    if (!in) return Error{cat("cannot read model file ", model_path.string())};
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    ModelRecord record;
    record.name = name.empty() ? model_path.stem().string() : std::move(name);
    record.file_sha256 = sha256_hex(bytes);
    record.training_config_json = training_config_json(chain);
    record.validation_metrics_json = validation_metrics_json(chain);
    return add_model(library, record);
}

}  // namespace reachdb::db
