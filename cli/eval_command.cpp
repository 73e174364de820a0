// reachdb eval: a trained chain on ground-truth motions it never trained on:
// the validation split of the library it was trained on (with the motions
// added since), or the whole of any other library. Reported: the
// output-vector MSE (teacher-forced and chained, raw and normalised, against
// the mean-motion baseline and the paper's 0.0002), and synthesized motions
// against the ground truth of the same parameters, before and after the IK
// post-processing. On its own library the summary is stored in the model's
// validation_metrics; on another it is only printed (those metrics are of
// the model's own split), and a failed evaluation is never stored.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/commands.hpp"
#include "cli/fps_option.hpp"
#include "cli/integer_option.hpp"
#include "cli/json_text.hpp"
#include "cli/model_option.hpp"
#include "cli/progress_line.hpp"
#include "cli/training_source.hpp"
#include "core/blend/blend_method.hpp"
#include "core/blend/generator_maker.hpp"
#include "core/nn/chain_evaluation.hpp"
#include "core/nn/ik_correction.hpp"
#include "core/nn/measured_synthesis.hpp"
#include "core/nn/synthesis_evaluation.hpp"
#include "core/text.hpp"
#include "db/model_metrics.hpp"
#include "db/model_registry.hpp"
#include "db/sha256.hpp"
#include "exporters/model_file.hpp"

namespace reachdb::cli {

namespace {

// Paper, section 2.3: "the mean squared error of the overall output vector".
constexpr double kPaperMse = 0.0002;

struct EvalCli {
    std::string library;
    std::string model;
    bool json = false;
    bool quiet = false;
    std::int64_t limit = 0;  // 0: every held-out motion
    bool no_ik = false;
    double fps = 30;
    // Set: the methods compared (network, generator, knn, rbf, barycentric) on n held-out requests.
    std::vector<std::string> methods;
    std::int64_t n = 2000;
    int threads = 0;
    std::string weights;  // empty: as stored
};

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json mse_json(double raw, double normalized, const std::vector<double>& per_raw,
              const std::vector<double>& per_norm) {
    json a = json::array(), b = json::array();
    for (double v : per_raw) a.push_back(number(v));
    for (double v : per_norm) b.push_back(number(v));
    return {{"raw", number(raw)},
            {"normalized", number(normalized)},
            {"per_network_raw", a},
            {"per_network_normalized", b}};
}

json spread_json(const nn::Spread& s) {
    return {{"mean", number(s.mean)},
            {"min", number(s.min)},
            {"p5", number(s.p5)},
            {"p95", number(s.p95)},
            {"max", number(s.max)}};
}

json summary_json(const nn::MotionErrorSummary& s) {
    return {{"motions", s.motions},
            {"pose_mse", spread_json(s.pose_mse)},
            {"jerk_mps3", spread_json(s.jerk_mps3)},
            {"failed", s.failed},
            {"hand_position_m", spread_json(s.hand_position_m)},
            {"hand_rotation_rad", spread_json(s.hand_rotation_rad)},
            {"joint_position_m", spread_json(s.joint_position_m)},
            {"foot_slide_m", spread_json(s.foot_slide_m)},
            {"min_clearance_m", spread_json(s.min_clearance_m)},
            {"limit_violation_rad", spread_json(s.limit_violation_rad)},
            {"collision_rate", number(s.collision_rate)},
            {"limit_violation_rate", number(s.limit_violation_rate)},
            {"head_goal_angle_rad", spread_json(s.head_goal_angle_rad)},
            {"end_hand_speed_mps", spread_json(s.end_hand_speed_mps)},
            {"end_drift_m", spread_json(s.end_drift_m)},
            {"knee_first_step_rad", spread_json(s.knee_first_step_rad)},
            {"gaze_leads_rate", number(s.gaze_leads_rate)},
            {"trunk_toward_rate", number(s.trunk_toward_rate)},
            {"free_arm_natural_rate", number(s.free_arm_natural_rate)}};
}

// With the wall time per motion: for the method comparison only, so the
// model's stored summary stays the same for the same model and data.
json timed_summary_json(const nn::MotionErrorSummary& s) {
    json j = summary_json(s);
    j["seconds_per_motion"] = number(s.seconds_per_motion);
    return j;
}

std::string fixed(double v, int digits) {
    if (!std::isfinite(v)) return "-";
    std::ostringstream out;
    out << std::fixed << std::setprecision(digits) << v;
    return out.str();
}

std::string sci(double v) {
    if (!std::isfinite(v)) return "-";
    std::ostringstream out;
    out << std::scientific << std::setprecision(3) << v;
    return out.str();
}

// "mean / p95 / max" in a unit (errors: large is bad).
std::string spread_text(const nn::Spread& s, double scale, int digits) {
    return cat(fixed(s.mean * scale, digits), " / ", fixed(s.p95 * scale, digits), " / ",
               fixed(s.max * scale, digits));
}
// "mean / p5 / min" (margins: small is bad).
std::string low_spread_text(const nn::Spread& s, double scale, int digits) {
    return cat(fixed(s.mean * scale, digits), " / ", fixed(s.p5 * scale, digits), " / ",
               fixed(s.min * scale, digits));
}

// The split names of the summary's "split".
constexpr const char* kModelSplit = "model-validation";  // the library it was trained on
constexpr const char* kWholeLibrary = "whole-library";   // a library it never saw

std::string split_text(const std::string& split) {
    return split == kModelSplit
               ? "the model's validation split of its training library, and motions added since"
               : "the whole library: the model never saw it";
}

void print_table(const json& j, const nn::ChainAccuracy& acc, const nn::ChainAccuracy& base,
                 const nn::SynthesisEvaluation& syn, bool with_ik,
                 const nn::SynthesisEvaluationParams& sp) {
    std::ostream& out = std::cout;
    out << "model " << j["model"].get<std::string>() << " on " << j["held_out_motions"].get<long>()
        << " held-out motions of " << j["library"].get<std::string>() << " ("
        << split_text(j["split"].get<std::string>()) << ")\n"
        << "recipe: " << j["recipe"].get<std::string>() << ", weights "
        << j["weights"].get<std::string>() << "\n\n";
    out << std::left << std::setw(34) << "MSE of the output vector" << std::setw(14) << "raw"
        << "normalised\n";
    auto row = [&](const std::string& name, double raw, double norm) {
        out << "  " << std::setw(32) << name << std::setw(14) << sci(raw) << sci(norm) << "\n";
    };
    row("teacher-forced", acc.teacher_forced_raw_mean, acc.teacher_forced_normalized_mean);
    row("chained (as synthesized)", acc.chained_raw_mean, acc.chained_normalized_mean);
    row("mean-motion baseline", base.chained_raw_mean, base.chained_normalized_mean);
    row("paper (section 2.3)", kPaperMse, kPaperMse);
    out << "\nper network, normalised MSE:  teacher-forced  chained     baseline\n";
    for (int i = 0; i < kNetworkCount; ++i)
        out << "  network " << std::setw(21) << i + 1 << std::setw(16)
            << sci(acc.teacher_forced_normalized[std::size_t(i)]) << std::setw(12)
            << sci(acc.chained_normalized[std::size_t(i)])
            << sci(base.chained_normalized[std::size_t(i)]) << "\n";
    out << "\nsynthesized vs ground truth, mean / p95 / max over motions\n";
    out << "  " << std::setw(40) << "" << std::setw(26) << "before IK" << std::setw(26)
        << (with_ik ? "after IK" : "") << "ground truth\n";
    auto line = [&](const std::string& name, auto figure) {
        out << "  " << std::setw(40) << name << std::setw(26) << figure(syn.before) << std::setw(26)
            << (with_ik ? figure(syn.after) : std::string()) << figure(syn.ground_truth) << "\n";
    };
    const double deg = 180.0 / 3.14159265358979323846;
    line("final hand position error, mm",
         [](const auto& s) { return spread_text(s.hand_position_m, 1e3, 1); });
    line("final hand rotation error, deg",
         [&](const auto& s) { return spread_text(s.hand_rotation_rad, deg, 2); });
    line("mean joint position error, mm",
         [](const auto& s) { return spread_text(s.joint_position_m, 1e3, 1); });
    line("max foot slide, mm", [](const auto& s) { return spread_text(s.foot_slide_m, 1e3, 2); });
    line("min self-clearance, mm (mean/p5/min)",
         [](const auto& s) { return low_spread_text(s.min_clearance_m, 1e3, 1); });
    line("joint-limit excess, deg",
         [&](const auto& s) { return spread_text(s.limit_violation_rad, deg, 2); });
    line(cat("self-collision rate (< ", sp.clearance_margin_m * 1e3, " mm)"),
         [](const auto& s) { return cat(fixed(100 * s.collision_rate, 1), " %"); });
    line(cat("joint-limit violation rate (> ", fixed(sp.limit_tolerance_rad * deg, 1), " deg)"),
         [](const auto& s) { return cat(fixed(100 * s.limit_violation_rate, 1), " %"); });
    const auto percent = [](double rate) { return cat(fixed(100 * rate, 1), " %"); };
    line("head-to-goal angle at the end, deg",
         [&](const auto& s) { return spread_text(s.head_goal_angle_rad, deg, 1); });
    line("gaze onset before hand onset", [&](const auto& s) { return percent(s.gaze_leads_rate); });
    line("trunk lean toward the goal (> 5 deg)",
         [&](const auto& s) { return percent(s.trunk_toward_rate); });
    line("free arm hanging or counter-moving",
         [&](const auto& s) { return percent(s.free_arm_natural_rate); });
    line("last-frame palm speed, m/s",
         [](const auto& s) { return spread_text(s.end_hand_speed_mps, 1, 3); });
    line("palm off the goal, last 0.1 s, mm",
         [](const auto& s) { return spread_text(s.end_drift_m, 1e3, 1); });
    line("first-frame knee change, deg",
         [&](const auto& s) { return spread_text(s.knee_first_step_rad, deg, 2); });
    line("motions measured / failed",
         [](const auto& s) { return cat(s.motions, " / ", s.failed); });
    out << "(joint position error: at the 11 keyframe times of each motion's own duration)\n";
}

// The model's row (by the file's SHA-256, registered when missing) gets the
// summary under "eval", next to the per-network losses training stored.
int64_t store_summary(const EvalCli& cli, const nn::NetworkChain& chain, const json& summary) {
    std::ifstream in(cli.model, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    auto lib = unwrap(db::Library::open(cli.library, {.access = db::Access::kReadWrite}));
    auto found = unwrap(db::find_model_by_sha256(lib, db::sha256_hex(bytes)));
    int64_t id = 0;
    if (found) {
        id = *found;
    } else {
        id = unwrap(db::register_model(lib, cli.model, chain));
    }
    auto text = unwrap(db::model_validation_metrics(lib, id));
    json metrics = json::accept(text) ? json::parse(text) : json::object();
    if (!metrics.is_object()) metrics = json::object();
    metrics["eval"] = summary;
    check(db::set_model_validation_metrics(lib, id, metrics.dump()));
    return id;
}

// The methods `--methods` compares, in the order of the report.
constexpr const char* kMethodNames[] = {"network", "generator", "knn", "rbf", "barycentric"};

// One row of the comparison: a method's figures raw and after the IK.
struct MethodResult {
    std::string name;
    nn::SynthesisEvaluation e;
};

void print_comparison(const json& j, const std::vector<MethodResult>& results, bool with_ik) {
    std::ostream& out = std::cout;
    out << "## Methods on " << j["requests"].get<long>() << " held-out requests of "
        << j["library"].get<std::string>() << "\n\n"
        << "held out: " << j["split"].get<std::string>()
        << "; examples for blending: " << j["examples"].get<long>()
        << " training motions; ground truth: the generator\n\n";
    const double deg = 180.0 / 3.14159265358979323846;
    out << "| method | IK | pose MSE | hand mm (mean / p95) | hand rot deg (mean / p95) | "
           "joint mm | foot slide mm | collision % | limit % | jerk m/s^3 | ms / motion | "
           "failed |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    auto row = [&](const std::string& name, const char* ik, const nn::MotionErrorSummary& s) {
        out << "| " << name << " | " << ik << " | " << sci(s.pose_mse.mean) << " | "
            << fixed(s.hand_position_m.mean * 1e3, 1) << " / "
            << fixed(s.hand_position_m.p95 * 1e3, 1) << " | "
            << fixed(s.hand_rotation_rad.mean * deg, 2) << " / "
            << fixed(s.hand_rotation_rad.p95 * deg, 2) << " | "
            << fixed(s.joint_position_m.mean * 1e3, 1) << " | "
            << fixed(s.foot_slide_m.mean * 1e3, 2) << " | " << fixed(100 * s.collision_rate, 1)
            << " | " << fixed(100 * s.limit_violation_rate, 1) << " | "
            << fixed(s.jerk_mps3.mean, 1) << " | " << fixed(s.seconds_per_motion * 1e3, 3) << " | "
            << s.failed << " |\n";
    };
    for (const MethodResult& r : results) {
        row(r.name, "raw", r.e.before);
        if (with_ik) row(r.name, "after", r.e.after);
    }
    out << "\n(pose MSE: the 91-float pose vector at the keyframe times 1..10, raw units; joint "
           "error at the 11 keyframe times of each motion's own duration; the generator's rows "
           "are its own motions, which need no IK)\n";
}

// `reachdb eval LIBRARY --methods ...`: each method against the generator's
// ground truth for the same held-out requests; the blending methods draw on
// the training split.
void run_comparison(const EvalCli& cli) {
    if (cli.n < 1) fail(Error{cat("--n ", cli.n, " is invalid: valid is at least 1 request")});
    check_fps_option(cli.fps);
    if (cli.threads < 0)
        fail(Error{cat("--threads ", cli.threads, " is invalid: valid is 0 (all cores) or more")});
    if (cli.threads > 0) omp_set_num_threads(cli.threads);
    bool network = false;
    for (const std::string& m : cli.methods) {
        if (std::find(std::begin(kMethodNames), std::end(kMethodNames), m) ==
            std::end(kMethodNames))
            fail(Error{cat("--methods '", m,
                           "' is unknown: valid are network, generator, knn, rbf, barycentric")});
        network = network || m == "network";
    }
    std::optional<nn::NetworkChain> chain;
    if (!cli.model.empty()) chain = unwrap(load_model(cli.model));
    const TrainingSet set = load_training_set(
        cli.library, chain ? filter_from_label(chain->dataset.label) : TrainingFilter{});
    // Held out: the model's validation split (and motions added since) with a
    // model, else the library's own split (is_validation of each generated motion).
    std::vector<long> held;
    std::string split;
    if (chain) {
        nn::HeldOut h = nn::held_out_rows(*chain, set.dataset);
        held = std::move(h.rows);
        split = split_text(h.trained_here ? kModelSplit : kWholeLibrary);
    } else {
        held = set.split.validation;
        split = "the library's validation split";
    }
    std::vector<bool> is_held(set.data.motions.size(), false);
    for (long r : held) is_held[std::size_t(r)] = true;
    std::vector<Motion> examples;
    for (std::size_t r = 0; r < set.data.motions.size(); ++r)
        if (!is_held[r]) examples.push_back(set.data.motions[r]);
    if (examples.empty())
        fail(Error{cat(cli.library, ": no training motions left for the blending examples")});
    if (std::size_t(cli.n) < held.size()) held.resize(std::size_t(cli.n));

    // The ground truth of each request by the generator (a request it now
    // rejects is left out and counted).
    std::vector<ReachParams> requests;
    for (long r : held) requests.push_back(set.data.motions[std::size_t(r)].params);
    nn::SynthesisParams gp;
    gp.fps = cli.fps;
    const std::size_t passes = cli.no_ik ? 1 : 2;  // raw, and after IK
    ProgressLine progress(static_cast<int64_t>(requests.size() * (1 + passes * cli.methods.size())),
                          0, "motions", cli.quiet);
    int64_t done = 0;
    const auto generated = unwrap(nn::synthesize_measured(blend::generator_maker(), requests, gp));
    done += static_cast<int64_t>(requests.size());
    progress.update(done, "ground truth");
    std::vector<Motion> truth;
    for (const nn::MeasuredMotion& m : generated)
        if (m.motion) truth.push_back(*m.motion);
    if (truth.empty()) fail(Error{"the generator rejected every held-out request"});
    std::cerr << "reachdb: " << truth.size() << " requests (" << requests.size() - truth.size()
              << " rejected by the generator), " << examples.size() << " examples\n";

    const auto set_of = unwrap(blend::ExampleSet::make(examples));
    nn::SynthesisEvaluationParams sp;
    sp.fps = cli.fps;
    const char* current = "";
    sp.on_batch = [&](std::size_t n) {
        done += static_cast<int64_t>(n);
        progress.update(done, current);
    };
    const nn::CorrectorFactory corrector =
        cli.no_ik ? nn::CorrectorFactory{} : nn::make_ik_corrector();
    std::vector<MethodResult> results;
    for (const char* name : kMethodNames) {
        if (std::find(cli.methods.begin(), cli.methods.end(), name) == cli.methods.end()) continue;
        current = name;
        MethodResult r;
        r.name = name;
        const std::string n = name;
        if (n == "network") {
            r.e = unwrap(nn::evaluate_synthesis(*chain, truth, corrector, sp));
        } else if (n == "generator") {
            r.e = unwrap(nn::evaluate_synthesis(blend::generator_maker(), truth, corrector, sp));
        } else {
            const auto method = unwrap(blend::make_method(unwrap(blend::parse_method(n)), set_of));
            r.e = unwrap(
                nn::evaluate_synthesis(blend::blend_maker(*method, set_of), truth, corrector, sp));
        }
        results.push_back(std::move(r));
    }
    progress.finish();
    json methods = json::object();
    for (const MethodResult& r : results)
        methods[r.name] = {{"raw", timed_summary_json(r.e.before)},
                           {"after_ik", cli.no_ik ? json(nullptr) : timed_summary_json(r.e.after)}};
    const json j = {{"library", cli.library},
                    {"model", cli.model.empty() ? json(nullptr) : json(cli.model)},
                    {"split", split},
                    {"requests", long(truth.size())},
                    {"rejected_by_generator", long(requests.size() - truth.size())},
                    {"examples", long(examples.size())},
                    {"fps", cli.fps},
                    {"threads", cli.threads},
                    {"methods", methods}};
    if (cli.json)
        std::cout << json_text(j) << "\n";
    else
        print_comparison(j, results, !cli.no_ik);
}

void run_eval(const EvalCli& cli) {
    if (!cli.methods.empty()) return run_comparison(cli);
    if (cli.limit < 0)
        fail(Error{cat("--limit ", cli.limit, " is invalid: valid is 0 (all) or more")});
    check_fps_option(cli.fps);
    // Not a std::optional: GCC 12 at -O1 (cli/) flags reading it as maybe
    // uninitialised, which stops the portable build.
    const bool given = !cli.weights.empty();
    const nn::WeightPrecision weights =
        given ? weights_option(cli.weights) : nn::WeightPrecision::kFloat32;
    auto chain = unwrap(load_model(cli.model));
    const bool rounded = given && weights != chain.weights;
    if (rounded) {
        if (weights == nn::WeightPrecision::kFloat32)
            fail(Error{cat("--weights float32: ", cli.model,
                           " stores float16 weights; their float32 values are gone")});
        nn::round_weights(chain, weights);
    }
    const TrainingSet set = load_training_set(cli.library, filter_from_label(chain.dataset.label));
    nn::HeldOut held_out = nn::held_out_rows(chain, set.dataset);
    std::vector<long>& rows = held_out.rows;
    if (cli.limit > 0 && std::size_t(cli.limit) < rows.size()) rows.resize(std::size_t(cli.limit));
    const auto start = std::chrono::steady_clock::now();
    std::cerr << "reachdb: evaluating on " << rows.size() << " held-out motions\n";
    const nn::ChainAccuracy acc = nn::evaluate_accuracy(chain, set.dataset, rows);
    const nn::ChainAccuracy base = nn::evaluate_mean_baseline(chain, set.dataset, rows);
    std::vector<Motion> truth;
    truth.reserve(rows.size());
    for (long r : rows) truth.push_back(set.data.motions[std::size_t(r)]);
    nn::SynthesisEvaluationParams sp;
    sp.fps = cli.fps;
    ProgressLine progress(static_cast<int64_t>(truth.size() * (cli.no_ik ? 1 : 2)), 0, "motions",
                          cli.quiet);
    int64_t done = 0;
    sp.on_batch = [&](std::size_t n) {
        done += static_cast<int64_t>(n);
        progress.update(done, "synthesized and measured");
    };
    auto syn = unwrap(nn::evaluate_synthesis(
        chain, truth, cli.no_ik ? nn::CorrectorFactory{} : nn::make_ik_corrector(), sp));
    progress.finish();
    const double eval_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    json j = {
        {"model", cli.model},
        {"library", cli.library},
        {"held_out_motions", long(rows.size())},
        {"split", held_out.trained_here ? kModelSplit : kWholeLibrary},
        {"recipe", nn::recipe_text(chain.params)},
        {"weights", std::string(nn::weight_precision_name(chain.weights))},
        {"paper_mse", kPaperMse},
        {"mse",
         {{"teacher_forced",
           mse_json(acc.teacher_forced_raw_mean, acc.teacher_forced_normalized_mean,
                    acc.teacher_forced_raw, acc.teacher_forced_normalized)},
          {"chained", mse_json(acc.chained_raw_mean, acc.chained_normalized_mean, acc.chained_raw,
                               acc.chained_normalized)},
          {"mean_baseline", mse_json(base.chained_raw_mean, base.chained_normalized_mean,
                                     base.chained_raw, base.chained_normalized)}}},
        {"synthesis",
         {{"fps", cli.fps},
          {"clearance_margin_m", sp.clearance_margin_m},
          {"limit_tolerance_rad", sp.limit_tolerance_rad},
          {"joint_error_times", "the 11 keyframe times of each motion's own duration"},
          {"before_ik", summary_json(syn.before)},
          {"after_ik", cli.no_ik ? json(nullptr) : summary_json(syn.after)},
          {"ground_truth", summary_json(syn.ground_truth)}}},
        {"seconds", eval_s},
    };
    if (cli.json)
        std::cout << json_text(j) << "\n";
    else
        print_table(j, acc, base, syn, !cli.no_ik, sp);
    std::cout.flush();
    if (syn.before.motions == 0)
        fail(
            Error{cat("every one of the ", syn.before.failed,
                      " syntheses failed: nothing measured, the model's stored metrics are kept")});
    if (!held_out.trained_here || rounded) {
        std::cerr << "reachdb: evaluated in " << fixed(eval_s, 1) << " s; not stored: "
                  << (rounded ? cat("the weights were rounded to ", cli.weights, ", not the file's")
                              : cat("the model was not trained on ", cli.library))
                  << "\n";
        return;
    }
    const int64_t id = store_summary(cli, chain, j);
    std::cerr << "reachdb: evaluated in " << fixed(eval_s, 1) << " s; summary stored in model "
              << id << "'s validation_metrics in " << cli.library << "\n";
}

}  // namespace

void add_eval_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "eval",
        "Evaluate a trained chain on motions it never trained on\n(the validation split of its "
        "training library, or the whole of any other library): output MSE and synthesized "
        "motions against the ground truth, before and after the IK correction");
    auto o = std::make_shared<EvalCli>();
    cmd->add_option("library", o->library,
                    "Ground-truth library: the model's own (its validation split) or any other "
                    "(all of it)")
        ->required();
    cmd->add_option("--model", o->model, "Model file (.rdbn; default: the shipped model)");
    cmd->add_option("--methods", o->methods,
                    "Compare methods against the generator's ground truth: network, generator, "
                    "knn, rbf, barycentric (comma-separated)")
        ->delimiter(',');
    cmd->add_option("--n", o->n, "With --methods: held-out requests, the first N")
        ->capture_default_str()
        ->check(int64_in(1, std::numeric_limits<std::int64_t>::max()));
    cmd->add_option("--threads", o->threads, "With --methods: threads, 0: all cores")
        ->capture_default_str();
    cmd->add_flag("--json", o->json, "Print the summary as JSON");
    cmd->add_flag("--quiet", o->quiet, "No progress lines");
    cmd->add_option("--limit", o->limit, "Evaluate only the first N held-out motions (0: all)")
        ->capture_default_str()
        ->check(int64_in(0, std::numeric_limits<std::int64_t>::max()));
    cmd->add_flag("--no-ik", o->no_ik, "Skip the figures after the IK post-processing");
    cmd->add_option("--fps", o->fps, "Frame rate of the synthesized motions")
        ->capture_default_str();
    cmd->add_option("--weights", o->weights,
                    "Evaluate with the weights rounded to float16 (what a float16 model file "
                    "would give, to the bit) or as stored (float32)");
    cmd->callback([o] {
        const auto& m = o->methods;
        if (m.empty() || std::find(m.begin(), m.end(), "network") != m.end())
            o->model = model_or_default(o->model);
        run_eval(*o);
    });
}

}  // namespace reachdb::cli
