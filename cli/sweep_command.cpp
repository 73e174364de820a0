// reachdb sweep: a parameter-swept set of network motions into a library
// (docs/sweep.md): the model registered, the sweep recorded, a resumable job
// over the sweep's items, each batch synthesized at once through the chain
// (or made by the ground-truth generator, --method generator, or blended
// from a library's ground-truth examples, --method knn|rbf|barycentric),
// measured, and inserted with its job items in one transaction. Item i's
// motion depends only on the spec, the model and i's synthesis chunk, so a
// resumed run stores the same rows as an uninterrupted one.
#include <omp.h>

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <fstream>
#include <future>
#include <iostream>
#include <numeric>
#include <optional>

#include "cli/blend_examples.hpp"
#include "cli/commands.hpp"
#include "cli/integer_option.hpp"
#include "cli/model_option.hpp"
#include "cli/new_library_guard.hpp"
#include "cli/progress_line.hpp"
#include "cli/result_output.hpp"
#include "cli/sweep_spec.hpp"
#include "core/blend/blend_method.hpp"
#include "core/blend/generator_maker.hpp"
#include "core/nn/ik_correction.hpp"
#include "core/nn/measured_synthesis.hpp"
#include "core/text.hpp"
#include "db/catalog.hpp"
#include "db/job.hpp"
#include "db/library.hpp"
#include "db/model_registry.hpp"
#include "db/motion_store.hpp"
#include "db/sha256.hpp"
#include "db/training_data.hpp"
#include "exporters/model_file.hpp"

namespace reachdb::cli {

namespace {

constexpr int kDefaultBatch = 2000;
constexpr int kMaxBatch = 100'000;

struct SweepCli {
    std::string library = std::string(db::kDefaultLibraryPath);
    std::string model, name, method = "network";
    std::string examples;  // blending: the examples' library (default: the sweep's own)
    SweepOptions spec;
    int batch = kDefaultBatch;
    int threads = 0;
    bool no_ik = false;
    bool quiet = false;
    bool json = false;
};

// One transaction's work: the items it marks done and the rows it stores.
struct PreparedBatch {
    std::vector<int64_t> items;
    std::vector<db::MotionRecord> records;
    int64_t outside = 0, failed = 0;
    std::string first_failure;
};

struct SweepContext {
    const SweepSpec* spec;
    nn::MotionMaker maker;
    nn::SynthesisParams synthesis;
    std::optional<int64_t> model_id;  // network motions
    int64_t sweep_id = 0;
    // The shard's first sweep item: job item j is sweep item first_item + j.
    int64_t first_item = 0;
    int threads = 0;
};

// Synthesizes the requests of the batch's job items at once. A motion does not
// depend on which other requests share the batch, to the bit (docs/sweep.md,
// "Determinism").
PreparedBatch prepare(const SweepContext& c, std::vector<int64_t> items) {
    if (c.threads > 0) omp_set_num_threads(c.threads);  // per thread: this may run on a worker
    PreparedBatch b;
    WorkspaceCache workspaces;
    std::vector<ReachParams> requests;
    std::vector<int64_t> request_items;
    for (int64_t job_item : items) {
        const int64_t item = c.first_item + job_item;
        const ReachParams p = c.spec->request(static_cast<std::uint64_t>(item), workspaces);
        if (!workspaces.at(p.height_m).contains(p.goal_ws)) {
            ++b.outside;
            continue;
        }
        requests.push_back(p);
        request_items.push_back(item);
    }
    b.items = std::move(items);
    auto measured = unwrap(nn::synthesize_measured(c.maker, requests, c.synthesis));
    for (std::size_t k = 0; k < measured.size(); ++k) {
        nn::MeasuredMotion& m = measured[k];
        db::MotionRecord r;
        if (m.motion) {
            r.motion = std::move(*m.motion);
            r.model_id = c.model_id;
            r.sweep_id = c.sweep_id;
            r.gen_index = request_items[k];
            // The generator's motions are ground truth for training, not held out.
            if (r.motion.source == MotionSource::kGroundTruth) r.validation = false;
            if (c.spec->random > 0) r.seed = static_cast<int64_t>(c.spec->seed);
            if (auto s = r.validate(); !s) m.failure = s.error().message;
        }
        if (!m.failure.empty()) {
            ++b.failed;
            if (b.first_failure.empty())
                b.first_failure = cat("item ", request_items[k], ": ", m.failure);
            continue;
        }
        b.records.push_back(std::move(r));
    }
    return b;
}

// In one read of the file's size: through a stringstream the 25 MB of the
// paper's model were copied several times as the buffer grew.
std::string read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) fail(Error{cat("--model '", path, "' cannot be read")});
    std::string bytes(static_cast<std::size_t>(in.tellg()), '\0');
    in.seekg(0);
    if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size())))
        fail(Error{cat("--model '", path, "' cannot be read")});
    return bytes;
}

// The ground-truth right-hand motions a blending sweep draws from: those of
// --examples, else of the sweep's own library.
db::TrainingData load_examples(db::Library& lib, const SweepCli& cli) {
    constexpr std::string_view kWhatToDo =
        "generate some (reachdb generate) or name a library that has them with --examples";
    if (cli.examples.empty()) return load_blend_examples(lib, cli.library, kWhatToDo);
    auto from = unwrap(db::Library::open(cli.examples, {.access = db::Access::kReadOnly}));
    return load_blend_examples(from, cli.examples, kWhatToDo);
}

// The ids as one line of text, for their checksum.
std::string cat_ids(const std::vector<int64_t>& ids) {
    std::string text;
    for (int64_t id : ids) text += cat(id, "\n");
    return text;
}

void run_sweep(const SweepCli& cli) {
    SweepOptions so = cli.spec;
    so.ik = !cli.no_ik;
    SweepSpec spec = make_sweep_spec(so);
    if (cli.batch < 1 || cli.batch > kMaxBatch)
        fail(Error{cat("--batch ", cli.batch, " is out of range: valid is 1 to ", kMaxBatch)});
    if (cli.threads < 0 || cli.threads > 1024)
        fail(Error{
            cat("--threads ", cli.threads, " is out of range: valid is 0 (all cores) to 1024")});
    const bool network = cli.method == "network";
    const bool generator = cli.method == "generator";
    std::optional<blend::MethodKind> blending;
    if (!network && !generator) {
        auto kind = blend::parse_method(cli.method);
        if (!kind)
            fail(Error{cat("--method '", cli.method,
                           "' is unknown: valid are network, generator, knn, rbf, barycentric")});
        blending = *kind;
    }
    if (!network && !cli.model.empty())
        fail(Error{cat("--model is for --method network, not ", cli.method)});
    if (!blending && !cli.examples.empty())
        fail(Error{cat("--examples is for --method knn, rbf or barycentric, not ", cli.method)});
    spec.method = cli.method;
    std::optional<nn::NetworkChain> chain;
    if (network) {
        chain = unwrap(load_model(cli.model));
        spec.model_sha256 = db::sha256_hex(read_bytes(cli.model));
    }
    if (cli.threads > 0) {
        omp_set_num_threads(cli.threads);
        Eigen::setNbThreads(cli.threads);
    }

    NewLibraryGuard guard(cli.library);
    auto lib = unwrap(db::Library::open(cli.library, {.access = db::Access::kCreate}));
    std::optional<int64_t> model_id;
    if (chain) model_id = unwrap(db::register_model(lib, cli.model, *chain));
    // Blending: the examples, their parameter space and the method, which
    // the maker below refers to. Their ids enter the configuration, so other
    // examples make another sweep and job.
    db::TrainingData examples;
    std::optional<blend::ExampleSet> example_set;
    std::unique_ptr<blend::BlendMethod> method;
    if (blending) {
        examples = load_examples(lib, cli);
        example_set = unwrap(blend::ExampleSet::make(examples.motions));
        method = unwrap(blend::make_method(*blending, *example_set));
        spec.example_count = static_cast<int64_t>(examples.ids.size());
        spec.examples_sha256 = db::sha256_hex(cat_ids(examples.ids));
    }
    const std::string config = spec.config_json();
    const std::string name = cli.name.empty() ? spec.default_name() : cli.name;
    if (const auto other = unwrap(db::other_sweep_of_config(lib, config, name)))
        fail(Error{cat("this configuration was already swept into '", lib.path(), "' as '", *other,
                       "': its motions are that sweep's (query or export --sweep ", *other,
                       "); change a setting for another sweep")});
    auto sweep_id = unwrap(db::add_sweep(lib, {name,
                                               network ? cat("reachdb sweep --model ", cli.model)
                                                       : cat("reachdb sweep --method ", cli.method),
                                               config}));
    const auto first_item = static_cast<int64_t>(spec.shard_first());
    const auto item_count = static_cast<int64_t>(spec.shard_end()) - first_item;
    const std::string shard_text = spec.shard.count == 1 ? "" : cat(" shard ", spec.shard.text());
    auto job = unwrap(db::open_job(lib, spec.job_key(), item_count, cat(name, shard_text)));
    auto remaining = unwrap(db::remaining_items(lib, job));
    const int64_t left_before = remaining.count();
    const int64_t done_before = item_count - left_before;

    SweepContext ctx;
    ctx.spec = &spec;
    ctx.maker = chain    ? nn::chain_maker(*chain)
                : method ? blend::blend_maker(*method, *example_set)
                         : blend::generator_maker();
    ctx.synthesis.fps = spec.fps;
    ctx.synthesis.post_process = spec.ik;
    if (spec.ik) ctx.synthesis.corrector = nn::make_ik_corrector();
    ctx.model_id = model_id;
    ctx.sweep_id = sweep_id;
    ctx.first_item = first_item;
    ctx.threads = cli.threads;
    // Each batch is a run of consecutive remaining items, taken as it is due.
    auto next_batch = [&] {
        const db::ItemRange run = remaining.take(cli.batch);
        std::vector<int64_t> items(static_cast<std::size_t>(run.size()));
        std::iota(items.begin(), items.end(), run.first);
        return items;
    };

    ProgressLine progress(item_count, done_before, "items", cli.quiet);
    const auto start = std::chrono::steady_clock::now();
    auto elapsed_s = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    int64_t done_now = 0, stored_now = 0, outside_now = 0, failed_now = 0;
    std::string first_failure;
    // The next batch is synthesized on worker threads while this one is written.
    std::vector<int64_t> batch = next_batch();
    std::future<PreparedBatch> next;
    if (!batch.empty()) next = std::async(std::launch::async, prepare, std::cref(ctx), batch);
    while (!batch.empty()) {
        PreparedBatch b = next.get();
        batch = next_batch();
        if (!batch.empty()) next = std::async(std::launch::async, prepare, std::cref(ctx), batch);
        auto ids = unwrap(db::insert_motions(lib, b.records, {&job, b.items}));
        guard.keep();  // a resumable job is under way
        done_now += static_cast<int64_t>(b.items.size());
        stored_now += static_cast<int64_t>(b.records.size());
        outside_now += b.outside;
        failed_now += b.failed;
        if (first_failure.empty()) first_failure = b.first_failure;
        progress.update(done_now,
                        cat("skipped ", outside_now, " outside workspace, ", failed_now, " failed"),
                        batch.empty());
    }
    progress.finish();
    const double t = elapsed_s();
    auto stored = unwrap(db::sweep_motion_count(lib, sweep_id));
    const int64_t in_sweep = stored;
    std::cerr << "reachdb: " << (left_before == 0 ? "job already complete: " : "") << "sweep '"
              << name << "'" << shard_text << " in " << cli.library << ": " << in_sweep
              << " motions stored of " << item_count << " items, "
              << item_count - in_sweep - left_before + done_now
              << " skipped (goal outside the workspace or synthesis failed)";
    if (done_now > 0)
        std::cerr << "; this run " << stored_now << " stored, " << outside_now
                  << " outside the workspace, " << failed_now << " failed, in "
                  << cat(std::round(t * 10) / 10) << " s, "
                  << static_cast<long long>(static_cast<double>(done_now) / t) << " items/s";
    std::cerr << "\n";
    if (!first_failure.empty()) std::cerr << "reachdb: first failure: " << first_failure << "\n";
    ResultOutput result(cli.json);
    result.fields() = {{"library", cli.library},
                       {"sweep", name},
                       {"method", cli.method},
                       {"items", item_count},
                       {"stored", in_sweep},
                       {"this_run_stored", stored_now},
                       {"this_run_outside_workspace", outside_now},
                       {"this_run_failed", failed_now},
                       {"this_run_s", t}};
    if (!first_failure.empty()) result.fields()["first_failure"] = first_failure;
    result.finish();
}

}  // namespace

void add_sweep_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("sweep",
                                   "Synthesize a parameter sweep of reaches into a library\n"
                                   "With a trained network chain "
                                   "(resumable: re-run the same command to continue). Each "
                                   "parameter is MIN:MAX:STEP, A,B,C or one "
                                   "value; the sweep is their product, or --random N draws");
    auto o = std::make_shared<SweepCli>();
    SweepOptions& s = o->spec;
    cmd->add_option("library", o->library, "Library file (created when missing)")
        ->capture_default_str();
    cmd->add_option("--model", o->model,
                    "Model file (reachdb train; default: the shipped model), for --method network");
    cmd->add_option("--method", o->method,
                    "What makes the motions: network (the chain of --model), generator (the "
                    "ground-truth pipeline for each item) or a blend of ground-truth examples: "
                    "knn, rbf, barycentric (docs/blend.md)")
        ->capture_default_str();
    cmd->add_option("--examples", o->examples,
                    "For knn, rbf and barycentric: the library whose ground-truth motions are "
                    "the examples (default: the sweep's library)");
    cmd->add_option("--heights", s.heights, "Body heights, metres (1.40 to 2.10)")->required();
    cmd->add_option("--velocities", s.velocities, "Peak hand speeds, m/s")->required();
    cmd->add_option("--goal-x", s.goal_x, "Goal X, metres (+X is the character's left)");
    cmd->add_option("--goal-y", s.goal_y, "Goal Y, metres above the floor");
    cmd->add_option("--goal-z", s.goal_z, "Goal Z, metres in front (+Z)");
    cmd->add_option(
           "--goal-rot", s.goal_rot,
           "natural (fingers from a relaxed elbow toward the goal, thumb up, wrist mid-range), "
           "sampled "
           "(--random without goal axes: the generator's random rotations) or W,X,Y,Z;W,X,Y,Z;...")
        ->capture_default_str();
    cmd->add_option("--random", s.random,
                    "N random draws instead of the grid: MIN:MAX uniform, lists uniform "
                    "over their values; without --goal-x/y/z goals from the workspace")
        // 0 would silently mean the grid.
        ->check(int64_in(
            1, std::int64_t(kMaxSweepItems),
            cat("a count of 1 to ", kMaxSweepItems, " (leave --random out for the grid)")));
    cmd->add_option("--seed", s.seed, "Seed of the random draws")
        ->capture_default_str()
        ->check(seed_value());
    cmd->add_option("--shard", s.shard,
                    "K/N: only the sweep's items [n*K/N, n*(K+1)/N) of its n; merge the N files "
                    "with `reachdb merge`")
        ->capture_default_str();
    cmd->add_option("--fps", s.fps, "Dense frame rate, frames/s")->capture_default_str();
    cmd->add_flag("--no-ik", o->no_ik, "No IK post-processing");
    cmd->add_flag("--yes", s.yes, cat("Allow more than ", kMaxSweepWithoutYes, " motions"));
    cmd->add_option("--name", o->name,
                    "Sweep name (default: sweep- and a hash of the configuration)");
    cmd->add_option("--batch", o->batch,
                    "Motions synthesized at once and committed per transaction")
        ->capture_default_str();
    cmd->add_option("--threads", o->threads, "Threads, 0: all cores")->capture_default_str();
    cmd->add_flag("--quiet", o->quiet, "No progress lines");
    add_json_flag(cmd, o->json);
    cmd->callback([o] {
        if (o->method == "network") o->model = model_or_default(o->model);
        run_sweep(*o);
    });
}

}  // namespace reachdb::cli
