// reachdb train: the network chain (docs/network.md) trained on a library's
// ground-truth motions with the library's own validation split, a
// checkpoint after every epoch (re-running the same command resumes), and
// the finished model written atomically and registered in the library.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/integer_option.hpp"
#include "cli/model_option.hpp"
#include "cli/recipe_options.hpp"
#include "cli/result_output.hpp"
#include "cli/training_source.hpp"
#include "core/nn/chain_trainer.hpp"
#include "core/text.hpp"
#include "db/model_registry.hpp"
#include "exporters/model_file.hpp"

namespace reachdb::cli {

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int signal) {
    g_stop_signal = signal;
    // A second signal kills at once: the default action again.
    std::signal(signal, SIG_DFL);
}

struct TrainCli {
    std::string library;
    std::string output;
    std::string checkpoint;  // default: <output>.ckpt
    bool json = false;
    int epochs = 100;
    int batch = 128;
    std::string optimizer = "sgd";
    double learning_rate = NAN;  // default: the optimizer's (sgd 0.01, momentum 0.01, adam 0.001)
    std::string schedule = "constant";
    RecipeOptions recipe;
    std::string hand_loss = "0,0";
    std::string hand_loss_from = "root";
    int hand_loss_networks = kNetworkCount;
    std::string weights = "float32";
    int patience = 10;
    std::string hidden = "800,600";
    double dropout = 0.5;
    std::int64_t seed = 1;
    int threads = 0;
    std::string name;
    int stop_after_epochs = 0;  // 0: run to the end
    bool quiet = false;
    TrainingFilter filter;
};

// Keras' default rates: SGD 0.01 (the paper's), Adam 0.001.
double default_learning_rate(nn::OptimizerKind kind) {
    return kind == nn::OptimizerKind::kAdam ? 0.001 : 0.01;
}

std::vector<int> parse_hidden(const std::string& text) {
    std::vector<int> dims;
    std::stringstream in(text);
    std::string part;
    constexpr int kMaxWidth = 65536;  // the model file's bound
    while (std::getline(in, part, ',')) {
        std::size_t used = 0;
        int v = 0;
        try {
            v = std::stoi(part, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != part.size() || v < 1 || v > kMaxWidth)
            fail(
                Error{cat("--hidden '", text, "' is invalid: valid is comma-separated widths 1 to ",
                          kMaxWidth, ", e.g. 800,600")});
        dims.push_back(v);
    }
    if (dims.empty() || text.back() == ',')
        fail(Error{cat("--hidden '", text,
                       "' is invalid: valid is comma-separated widths, e.g. 800,600")});
    return dims;
}

// "POSITION,ROTATION": the two weights of the hand loss, each >= 0.
nn::HandLossParams parse_hand_loss(const std::string& text) {
    nn::HandLossParams h;
    char* end = nullptr;
    h.position_weight = std::strtod(text.c_str(), &end);
    const bool comma = end != text.c_str() && *end == ',';
    const char* rest = comma ? end + 1 : end;
    if (comma) h.rotation_weight = std::strtod(rest, &end);
    if (!comma || end == rest || *end != '\0' || !h.validate().ok())
        fail(Error{cat("--hand-loss '", text,
                       "' is invalid: valid is POSITION,ROTATION weights >= 0, e.g. 1,1 (0,0: the "
                       "pose MSE alone)")});
    return h;
}

nn::TrainParams train_params(const TrainCli& cli) {
    nn::TrainParams p;
    p.hidden_dims = parse_hidden(cli.hidden);
    auto kind = nn::parse_optimizer(cli.optimizer);
    if (!kind) fail(Error{cat("--optimizer: ", kind.error().message), kind.error().kind});
    auto schedule = nn::parse_schedule(cli.schedule);
    if (!schedule)
        fail(Error{cat("--schedule: ", schedule.error().message), schedule.error().kind});
    apply_recipe_options(cli.recipe, p);
    p.hand_loss = parse_hand_loss(cli.hand_loss);
    auto from = nn::parse_hand_loss_from(cli.hand_loss_from);
    if (!from)
        fail(Error{cat("--hand-loss-from '", cli.hand_loss_from,
                       "' is invalid: valid is root, pelvis or spine")});
    p.hand_loss.from = *from;
    p.hand_loss.networks = cli.hand_loss_networks;
    if (!p.hand_loss.validate())
        fail(Error{cat("--hand-loss-networks ", cli.hand_loss_networks,
                       " is invalid: valid is 1 to ", kNetworkCount,
                       " (the last networks of the chain)")});
    if (cli.epochs < 1)
        fail(Error{cat("--epochs ", cli.epochs, " is invalid: valid is at least 1")});
    if (cli.batch < 1) fail(Error{cat("--batch ", cli.batch, " is invalid: valid is at least 1")});
    if (cli.patience < 0)
        fail(Error{
            cat("--patience ", cli.patience, " is invalid: valid is 0 (off) or more epochs")});
    if (!(cli.dropout >= 0 && cli.dropout < 1))
        fail(Error{cat("--dropout ", cli.dropout, " is invalid: valid is 0 to below 1")});
    if (cli.seed < 0) fail(Error{cat("--seed ", cli.seed, " is invalid: valid is 0 or more")});
    if (cli.threads < 0 || cli.threads > 1024)
        fail(Error{
            cat("--threads ", cli.threads, " is out of range: valid is 0 (automatic) to 1024")});
    if (cli.stop_after_epochs < 0)
        fail(Error{cat("--stop-after-epochs ", cli.stop_after_epochs,
                       " is invalid: valid is 0 (off) or more")});
    p.optimizer.kind = *kind;
    p.optimizer.schedule = *schedule;
    p.optimizer.learning_rate =
        std::isnan(cli.learning_rate) ? default_learning_rate(*kind) : cli.learning_rate;
    if (!(p.optimizer.learning_rate > 0) || !std::isfinite(p.optimizer.learning_rate))
        fail(Error{cat("--learning-rate ", p.optimizer.learning_rate,
                       " is invalid: valid is a positive number")});
    p.epochs = cli.epochs;
    p.batch_size = cli.batch;
    p.patience = cli.patience;
    p.dropout_rate = float(cli.dropout);
    p.seed = std::uint64_t(cli.seed);
    p.threads = cli.threads;
    check(p.validate());
    return p;
}

// A file we will write: its folder must exist and be writable, and it must not be a folder.
void check_writable(const std::string& option, const std::filesystem::path& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        fail(Error{cat(option, " '", path.string(), "' is a directory: valid is a file path")});
    const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
    if (!std::filesystem::is_directory(dir, ec) || ::access(dir.c_str(), W_OK) != 0)
        fail(Error{cat(option, " '", path.string(), "' cannot be written: folder '", dir.string(),
                       "' does not exist or is not writable")});
}

// The first configuration field two runs disagree on, as "epochs 5 vs 10"; empty when equal.
std::string config_difference(const nn::TrainParams& a, const nn::TrainParams& b) {
    auto json_of = [](const nn::TrainParams& p) {
        nn::NetworkChain c;
        c.params = p;
        auto j = nlohmann::json::parse(db::training_config_json(c));
        j.erase("dataset");
        j["beta"] = {p.optimizer.beta1, p.optimizer.beta2, p.optimizer.epsilon};
        j["step"] = {p.optimizer.step_epochs, p.optimizer.step_factor, p.optimizer.min_fraction};
        return j;
    };
    const auto ja = json_of(a), jb = json_of(b);
    for (auto it = ja.begin(); it != ja.end(); ++it)
        if (!jb.contains(it.key()) || jb[it.key()] != it.value())
            return cat(it.key(), " ", it.value().dump(), " vs ",
                       jb.contains(it.key()) ? jb[it.key()].dump() : "none");
    for (auto it = jb.begin(); it != jb.end(); ++it)
        if (!ja.contains(it.key())) return cat(it.key(), " none vs ", it.value().dump());
    return {};
}

nn::ChainTrainingState start_or_resume(const TrainCli& cli, const std::string& checkpoint,
                                       const TrainingSet& set, const nn::TrainParams& params) {
    const std::string label = training_label(cli.library, cli.filter);
    auto fresh = nn::start_chain_training(set.dataset, params, label, set.split);
    if (!fresh) fail(Error{cat(cli.library, ": ", fresh.error().message), fresh.error().kind});
    std::error_code ec;
    if (!std::filesystem::exists(checkpoint, ec)) return std::move(*fresh);
    auto state = load_checkpoint(checkpoint);
    if (!state)
        fail(Error{cat("cannot resume: ", state.error().message, " (delete it to start afresh)"),
                   state.error().kind});
    const nn::DatasetIdentity &was = state->dataset, &now = fresh->dataset;
    if (was.hash != now.hash || was.motions != now.motions ||
        was.validation_rows != now.validation_rows)
        fail(Error{cat("checkpoint '", checkpoint, "' was made from another dataset (", was.motions,
                       " motions, ", was.label, "; now ", now.motions,
                       "): delete it or give another --checkpoint to start afresh")});
    if (const std::string diff = config_difference(state->params, params); !diff.empty())
        fail(Error{cat("checkpoint '", checkpoint, "' was made with another configuration (", diff,
                       "): re-run with the same options, or delete it to start afresh")});
    return std::move(*state);
}

void print_summary(const nn::NetworkChain& chain, std::ostream& out) {
    out << "network  best validation loss  best epoch  epochs run  early stop\n";
    for (std::size_t i = 0; i < chain.metrics.size(); ++i) {
        const nn::NetworkMetrics& m = chain.metrics[i];
        out << std::setw(7) << i + 1 << "  " << std::setw(20) << std::setprecision(5)
            << m.validation_loss << "  " << std::setw(10) << m.best_epoch + 1 << "  "
            << std::setw(10) << m.epochs_run << "  " << (m.early_stopped ? "yes" : "no") << "\n";
    }
}

void run_train(const TrainCli& cli) {
    const nn::TrainParams params = train_params(cli);
    if (cli.output.empty()) fail(Error{"-o/--output is required: the model file to write"});
    const nn::WeightPrecision weights = weights_option(cli.weights);
    const std::string checkpoint = cli.checkpoint.empty() ? cli.output + ".ckpt" : cli.checkpoint;
    check_writable("-o", cli.output);
    check_writable("--checkpoint", checkpoint);
    if (std::filesystem::path(checkpoint) == std::filesystem::path(cli.output))
        fail(Error{
            cat("--checkpoint '", checkpoint, "' is the output file: valid is another path")});

    // The model is registered in the library at the end: open it for writing
    // now (migrating an older schema) so hours of training never end in "read-only".
    unwrap(db::Library::open(cli.library, {.access = db::Access::kReadWrite}));
    const TrainingSet set = load_training_set(cli.library, cli.filter);
    nn::ChainTrainingState state = start_or_resume(cli, checkpoint, set, params);
    const bool resumed = state.current > 0 || !state.networks.empty();
    std::cerr << "reachdb: " << set.data.motions.size() << " ground-truth motions from "
              << cli.library << " (" << set.split.training.size() << " training, "
              << set.split.validation.size() << " held out by the library) loaded in " << std::fixed
              << std::setprecision(1) << set.load_s << " s" << std::defaultfloat;
    if (resumed)
        std::cerr << "; resuming from '" << checkpoint << "' at network " << state.current + 1
                  << "/" << kNetworkCount;
    std::cerr << "\n";

    g_stop_signal = 0;
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
    const bool tty = !cli.quiet && isatty(STDERR_FILENO);
    int epochs_this_run = 0;
    double seconds = 0, samples = 0;
    bool stopped_by_option = false;
    int last_network = state.current;
    Status saved;
    const Status trained = nn::train_chain(set.dataset, state, [&](const nn::ChainProgress& p) {
        ++epochs_this_run;
        seconds += p.epoch.seconds;
        samples += p.epoch.samples_per_s * p.epoch.seconds;
        if (!cli.quiet) {
            if (tty && p.network != last_network) std::cerr << "\n";
            std::cerr << (tty ? "\r\033[K" : "") << nn::format_progress(p, params.epochs)
                      << (tty ? "" : "\n") << std::flush;
        }
        last_network = p.network;
        saved = save_checkpoint(checkpoint, state);
        if (!saved.ok()) return false;
        stopped_by_option = cli.stop_after_epochs > 0 && epochs_this_run >= cli.stop_after_epochs;
        return g_stop_signal == 0 && !stopped_by_option;
    });
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (tty && epochs_this_run > 0) std::cerr << "\n";
    if (!saved.ok())
        fail(Error{cat("cannot save the checkpoint: ", saved.error().message), saved.error().kind});
    check(trained);
    if (!state.done()) {
        const std::string where = cat("network ", state.current + 1, "/", kNetworkCount);
        if (g_stop_signal != 0)
            fail(Error{cat("interrupted by signal ", int(g_stop_signal), " at ", where,
                           ": checkpoint saved to '", checkpoint,
                           "'; re-run the same command to resume")});
        std::cerr << "reachdb: stopped after " << epochs_this_run
                  << " epochs (--stop-after-epochs) at " << where << ": checkpoint saved to '"
                  << checkpoint << "'; re-run the same command to resume\n";
        return;
    }

    auto chain = unwrap(nn::finish_chain(state));
    nn::round_weights(chain, weights);
    check(save_model(cli.output, chain));
    auto lib = unwrap(db::Library::open(cli.library, {.access = db::Access::kReadWrite}));
    auto id = db::register_model(lib, cli.output, chain, cli.name);
    if (!id)
        fail(Error{cat("cannot register the model in ", cli.library, ": ", id.error().message),
                   id.error().kind});
    std::error_code ec;
    std::filesystem::remove(checkpoint, ec);

    if (cli.json) {
        ResultOutput out(true);
        nlohmann::ordered_json networks = nlohmann::ordered_json::array();
        for (const nn::NetworkMetrics& m : chain.metrics)
            networks.push_back({{"best_validation_loss", m.validation_loss},
                                {"best_epoch", m.best_epoch + 1},
                                {"epochs_run", m.epochs_run},
                                {"early_stopped", m.early_stopped}});
        out.fields() = {
            {"model", cli.output},    {"model_id", *id},
            {"library", cli.library}, {"epochs_this_run", epochs_this_run},
            {"training_s", seconds},  {"samples_per_s", seconds > 0 ? samples / seconds : 0.0},
            {"networks", networks}};
        return out.finish();
    }
    print_summary(chain, std::cout);
    std::cout << "trained " << epochs_this_run << " epochs in this run, " << std::fixed
              << std::setprecision(1) << seconds << " s of training, " << std::setprecision(0)
              << (seconds > 0 ? samples / seconds : 0.0) << " samples/s; model written to "
              << cli.output << ", registered as model " << *id << " in " << cli.library << "\n";
}

}  // namespace

void add_train_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "train",
        "Train the network chain on a library's ground-truth motions\nHolds out the library's "
        "validation split (resumable: re-run the same command to continue from its checkpoint)");
    auto o = std::make_shared<TrainCli>();
    cmd->add_option("library", o->library, "Library file with ground-truth motions")->required();
    cmd->add_option("-o,--output", o->output, "Model file to write (.rdbn)")->required();
    add_json_flag(cmd, o->json);
    cmd->add_option("--checkpoint", o->checkpoint,
                    "Checkpoint file, saved after every epoch (default: <output>.ckpt)");
    cmd->add_option("--epochs", o->epochs, "Epochs per network (paper: 100)")
        ->capture_default_str();
    cmd->add_option("--batch", o->batch, "Minibatch size (paper: 128)")->capture_default_str();
    cmd->add_option("--optimizer", o->optimizer, "sgd (the paper's), momentum or adam")
        ->capture_default_str();
    cmd->add_option("--learning-rate", o->learning_rate,
                    "Base learning rate (default: sgd/momentum 0.01, adam 0.001)")
        ->check(CLI::Validator(
            [](std::string& text) -> std::string {
                // NaN is the default's sentinel: given, it is refused, not taken as the default.
                char* end = nullptr;
                const double v = std::strtod(text.c_str(), &end);
                return end != text.c_str() && *end == '\0' && std::isfinite(v) && v > 0
                           ? std::string()
                           : text + " is invalid: valid is a positive finite number";
            },
            "RATE > 0"));
    cmd->add_option("--schedule", o->schedule, "Learning-rate schedule: constant, step or cosine")
        ->capture_default_str();
    add_recipe_options(cmd, o->recipe);
    cmd->add_option("--hand-loss", o->hand_loss,
                    "POSITION,ROTATION weights of the palm position and hand rotation error "
                    "(through forward kinematics) beside the pose MSE; 0,0 is the paper's loss")
        ->capture_default_str();
    cmd->add_option("--hand-loss-from", o->hand_loss_from,
                    "What the hand loss may move: root (the root position and the chain to the "
                    "hand), pelvis (not the root position) or spine (the trunk and arm only; the "
                    "legs and pelvis follow the pose MSE)")
        ->capture_default_str();
    cmd->add_option("--hand-loss-networks", o->hand_loss_networks,
                    "How many of the chain's last networks the hand loss trains (the ones "
                    "before learn the pose MSE alone)")
        ->capture_default_str();
    cmd->add_option("--weights", o->weights,
                    "How the model file stores the weights: float32, or float16 (half the "
                    "size; the checkpoint keeps float32)")
        ->capture_default_str();
    cmd->add_option("--patience", o->patience,
                    "Early stopping: epochs without a better validation loss, 0 = off")
        ->capture_default_str();
    cmd->add_option("--hidden", o->hidden, "Hidden layer widths (paper: 800,600)")
        ->capture_default_str();
    cmd->add_option("--dropout", o->dropout, "Dropout rate on the hidden layers (paper: 0.5)")
        ->capture_default_str();
    cmd->add_option("--seed", o->seed, "Seed of initialisation, shuffles and dropout")
        ->check(seed_value())
        ->capture_default_str();
    cmd->add_option("--threads", o->threads,
                    "Threads, 0: automatic (all cores or one, whichever runs faster as the load "
                    "changes); the weights are the same on any count")
        ->capture_default_str();
    cmd->add_option("--name", o->name,
                    "Name of the models row (default: the file name without extension)");
    cmd->add_option("--stop-after-epochs", o->stop_after_epochs,
                    "Stop after this many epochs in this run, checkpoint saved (0: run to the end)")
        ->capture_default_str();
    cmd->add_flag("--quiet", o->quiet, "No progress lines");
    add_training_filter_options(cmd, o->filter);
    cmd->callback([o] { run_train(*o); });
}

}  // namespace reachdb::cli
