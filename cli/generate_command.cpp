// reachdb generate: ground-truth reach motions sampled as the paper does
// (section 2.3) into a library, on all cores, batch by batch in BEGIN
// IMMEDIATE transactions, resumable. Motion i is made from (seed, i) alone,
// so thread count, batch size, shards and interruptions never change the rows.

#include <chrono>
#include <cmath>
#include <future>
#include <iostream>
#include <optional>

#include "cli/commands.hpp"
#include "cli/generate_spec.hpp"
#include "cli/integer_option.hpp"
#include "cli/new_library_guard.hpp"
#include "cli/progress_line.hpp"
#include "cli/result_output.hpp"
#include "core/generate/batch.hpp"
#include "core/text.hpp"
#include "db/catalog.hpp"
#include "db/job.hpp"
#include "db/library.hpp"
#include "db/motion_store.hpp"

namespace reachdb::cli {

namespace {

// Motions per transaction: large enough that commits cost little next to
// generation, small enough that an interruption loses seconds of work.
constexpr int kDefaultBatch = 512;
constexpr int kMaxBatch = 100'000;

struct GenerateCli {
    std::string library = std::string(db::kDefaultLibraryPath);
    std::int64_t count = 0;  // signed: CLI11 wraps -1 into an unsigned option
    std::int64_t seed = 1;
    std::string shard = "0/1";
    int threads = 0;
    int batch = kDefaultBatch;
    std::string heights = "1.5:2.0:0.1";
    std::string velocity = "0.8:2.0";
    std::string goal_height_h = "0.285:1.10";
    double rotation_tolerance_deg = 0.5;
    std::string hand = "right";
    SamplingOptions sampling;
    GenerateOptions generate;
    bool quiet = false;
    bool json = false;
};

std::string rejection_text(const std::array<std::int64_t, kRejectReasonCount>& rejected) {
    std::string out;
    for (int r = 0; r < kRejectReasonCount; ++r) {
        if (rejected[r] == 0) continue;
        out += cat(out.empty() ? "" : ", ", reject_reason_name(static_cast<RejectReason>(r)), " ",
                   rejected[r]);
    }
    return out.empty() ? "none" : out;
}

// Counts stored by earlier runs of the job (the same transactions marked its items done).
std::array<std::int64_t, kRejectReasonCount> stored_rejections(db::Library& lib,
                                                               const db::Job& job) {
    std::array<std::int64_t, kRejectReasonCount> out{};
    auto stored = unwrap(db::job_rejections(lib, job));
    for (const auto& [reason, count] : stored)
        for (int r = 0; r < kRejectReasonCount; ++r)
            if (reason == reject_reason_name(static_cast<RejectReason>(r))) out[r] += count;
    return out;
}

// One batch's rows, its job items and its rejection counts, all in one
// BEGIN IMMEDIATE transaction: after a kill either all of it is there or none.
void write_batch(db::Library& lib, const db::Job& job, std::int64_t sweep_id, std::uint64_t seed,
                 std::uint64_t first_item, const std::vector<BatchItem>& items,
                 std::array<std::int64_t, kRejectReasonCount>& rejected) {
    std::array<std::int64_t, kRejectReasonCount> batch_rejected{};
    auto txn = unwrap(db::WriteTransaction::begin(lib));
    std::vector<db::MotionRecord> records;
    std::vector<std::int64_t> job_items;
    job_items.reserve(items.size());
    for (size_t k = 0; k < items.size(); ++k) {
        const BatchItem& item = items[k];
        job_items.push_back(static_cast<std::int64_t>(first_item + k));
        if (!item.outcome.accepted()) {
            ++batch_rejected[static_cast<int>(item.outcome.rejected().reason)];
            continue;
        }
        db::MotionRecord& record = records.emplace_back();
        record.sweep_id = sweep_id;
        record.seed = static_cast<std::int64_t>(seed);
        record.motion = item.outcome.motion();
        record.gen_index = static_cast<std::int64_t>(item.index);
        record.validation = item.validation;
    }
    // One pass for the batch: the goals go into the R*Tree together (db/goal_rtree.hpp).
    unwrap(db::insert_motions_in_transaction(lib, records, {&job, job_items}));
    for (int r = 0; r < kRejectReasonCount; ++r) {
        if (batch_rejected[r] == 0) continue;
        if (auto s = db::add_job_rejections(
                lib, job, reject_reason_name(static_cast<RejectReason>(r)), batch_rejected[r]);
            !s)
            fail(s.error());
    }
    check(txn.commit());
    for (int r = 0; r < kRejectReasonCount; ++r) rejected[r] += batch_rejected[r];
}

void run_generate(const GenerateCli& cli) {
    if (cli.count < 1)
        fail(Error{cat("--count ", cli.count, " is invalid: valid is at least 1 motion index")});
    if (cli.seed < 0) fail(Error{cat("--seed ", cli.seed, " is invalid: valid is 0 or more")});
    SamplingOptions sampling = cli.sampling;
    const auto hands = parse_hand_choice(cli.hand);
    if (!hands)
        fail(Error{cat("--hand '", cli.hand, "' is invalid: valid is right, left or both")});
    sampling.hands = *hands;
    GenerateSpec spec = make_generate_spec(static_cast<std::uint64_t>(cli.count),
                                           static_cast<std::uint64_t>(cli.seed), cli.shard,
                                           cli.heights, cli.velocity, cli.goal_height_h,
                                           cli.rotation_tolerance_deg, sampling, cli.generate);
    if (cli.batch < 1 || cli.batch > kMaxBatch)
        fail(Error{cat("--batch ", cli.batch, " is out of range: valid is 1 to ", kMaxBatch)});
    if (cli.threads < 0 || cli.threads > 1024)
        fail(Error{
            cat("--threads ", cli.threads, " is out of range: valid is 0 (all cores) to 1024")});

    NewLibraryGuard guard(cli.library);
    auto lib = unwrap(db::Library::open(cli.library, {.access = db::Access::kCreate}));
    const std::string config = spec.config_json();
    // Refused rather than stored twice: duplicates would fall on both sides
    // of a train/validation split.
    if (const auto stored = unwrap(db::generated_by_another_count(
            lib, config, static_cast<std::int64_t>(spec.shard_first()),
            static_cast<std::int64_t>(spec.shard_end()))))
        fail(Error{cat("'", lib.path(), "' already holds ", stored->motions, " motions of indices ",
                       stored->first, "..", stored->last, " from '", stored->description,
                       "' (same seed and options): --count ", spec.count,
                       " would store them again; use another --seed for new motions, or that "
                       "run's --count to resume it")});
    const std::string sweep_name = spec.sweep_name();
    auto sweep_id = unwrap(db::add_sweep(
        lib,
        {sweep_name, cat("reachdb generate --count ", spec.count, " --seed ", spec.seed), config}));
    const std::string key = cat(config, " shard ", spec.shard.text());
    const std::uint64_t first_index = spec.shard_first();
    const std::uint64_t item_count = spec.shard_end() - first_index;
    auto job = unwrap(db::open_job(lib, key, static_cast<std::int64_t>(item_count),
                                   cat(sweep_name, " shard ", spec.shard.text())));
    auto remaining = unwrap(db::remaining_items(lib, job));
    auto rejected = stored_rejections(lib, job);
    const std::uint64_t left_before = static_cast<std::uint64_t>(remaining.count());
    const std::uint64_t done_before = item_count - left_before;

    // Each batch is a run of consecutive remaining items, taken as it is due.
    auto batch_options = [&](const db::ItemRange& run) {
        BatchOptions o;
        o.seed = spec.seed;
        o.first_index = first_index + static_cast<std::uint64_t>(run.first);
        o.count = static_cast<std::uint64_t>(run.size());
        o.threads = cli.threads;
        o.sampling = spec.sampling;
        o.generate = spec.generate;
        return o;
    };

    ProgressLine progress(static_cast<int64_t>(item_count), static_cast<int64_t>(done_before),
                          "indices", cli.quiet);
    const auto start = std::chrono::steady_clock::now();
    std::uint64_t done_now = 0;
    auto elapsed_s = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    // The next batch generates on the worker threads while this one is written.
    db::ItemRange run = remaining.take(cli.batch);
    std::future<Result<std::vector<BatchItem>>> next;
    if (!run.empty()) next = std::async(std::launch::async, generate_batch, batch_options(run));
    while (!run.empty()) {
        auto items = unwrap(next.get());
        const db::ItemRange following = remaining.take(cli.batch);
        if (!following.empty())
            next = std::async(std::launch::async, generate_batch, batch_options(following));
        write_batch(lib, job, sweep_id, spec.seed, static_cast<std::uint64_t>(run.first), items,
                    rejected);
        guard.keep();  // a resumable job is under way
        done_now += static_cast<std::uint64_t>(run.size());
        run = following;
        progress.update(static_cast<int64_t>(done_now), cat("rejected: ", rejection_text(rejected)),
                        run.empty());
    }
    progress.finish();
    std::int64_t rejected_total = 0;
    for (auto n : rejected) rejected_total += n;
    const double t = elapsed_s();
    const auto total_done = done_before + done_now;
    std::cerr << "reachdb: " << (left_before == 0 ? "job already complete: " : "generated ")
              << total_done << " of " << item_count << " indices " << first_index << ".."
              << spec.shard_end() << " (shard " << spec.shard.text() << ", seed " << spec.seed
              << ") into " << cli.library << ": "
              << static_cast<std::int64_t>(total_done) - rejected_total << " accepted, "
              << rejected_total << " rejected (" << rejection_text(rejected) << ")";
    if (done_now > 0)
        std::cerr << "; this run " << done_now << " in " << cat(std::round(t * 10) / 10) << " s, "
                  << static_cast<long long>(static_cast<double>(done_now) / t) << " indices/s";
    std::cerr << "\n";
    ResultOutput result(cli.json);
    nlohmann::ordered_json reasons = nlohmann::ordered_json::object();
    for (int r = 0; r < kRejectReasonCount; ++r)
        reasons[std::string(reject_reason_name(static_cast<RejectReason>(r)))] = rejected[r];
    result.fields() = {{"library", cli.library},
                       {"seed", spec.seed},
                       {"shard", spec.shard.text()},
                       {"indices", total_done},
                       {"accepted", static_cast<std::int64_t>(total_done) - rejected_total},
                       {"rejected", reasons},
                       {"this_run_indices", done_now},
                       {"this_run_s", t}};
    result.finish();
}

}  // namespace

void add_generate_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "generate",
        "Generate ground-truth reach motions into a library\n(resumable: re-run the same command "
        "to "
        "continue). --count is the number of sampled indices; rejected samples are counted by "
        "reason");
    auto o = std::make_shared<GenerateCli>();
    cmd->add_option("library", o->library, "Library file (created when missing)")
        ->capture_default_str();
    cmd->add_option("--count", o->count, "Sampled motion indices 0..count-1 (accepted + rejected)")
        ->required()
        ->check(int64_in(1, std::int64_t(kMaxGenerateCount)));
    cmd->add_option("--seed", o->seed, "Run seed: motion i depends only on (seed, i)")
        ->capture_default_str()
        ->check(seed_value());
    cmd->add_option("--shard", o->shard,
                    "K/N: only the contiguous index range [count*K/N, count*(K+1)/N); merge the N "
                    "files with `reachdb merge`")
        ->capture_default_str();
    cmd->add_option("--threads", o->threads, "Worker threads, 0: all cores")->capture_default_str();
    cmd->add_option("--batch", o->batch, "Motion indices per transaction")->capture_default_str();
    cmd->add_flag("--quiet", o->quiet, "No progress lines");
    add_json_flag(cmd, o->json);
    SamplingOptions& s = o->sampling;
    GenerateOptions& g = o->generate;
    auto* sampling = "Sampling";
    cmd->add_option("--heights", o->heights,
                    "Body heights MIN:MAX:STEP in metres (STEP 0: uniform)")
        ->capture_default_str()
        ->group(sampling);
    cmd->add_option("--velocity", o->velocity, "Peak hand speed MIN:MAX in m/s, uniform")
        ->capture_default_str()
        ->group(sampling);
    cmd->add_option("--goal-height-h", o->goal_height_h,
                    "Goal height MIN:MAX as fractions of body height")
        ->capture_default_str()
        ->group(sampling);
    cmd->add_option("--hand", o->hand,
                    "Reaching hand: right, left (mirror images of right-hand reaches) or both "
                    "(index i's hand from (seed, i), half each)")
        ->capture_default_str()
        ->group(sampling);
    cmd->add_option("--max-left-h", s.max_left_x_h,
                    "How far goals cross the midline to the left, fraction of height")
        ->capture_default_str()
        ->group(sampling);
    cmd->add_option("--min-front-h", s.min_front_z_h,
                    "How far goals lie behind the shoulders (-Z), fraction of height")
        ->capture_default_str()
        ->group(sampling);
    cmd->add_option("--arm-extension", s.arm_extension,
                    "Goals within this fraction of the arm's reach")
        ->capture_default_str()
        ->group(sampling);
    cmd->add_option("--max-lean-deg", s.max_lean_deg,
                    "Trunk lean about the hips the workspace assumes, degrees")
        ->capture_default_str()
        ->group(sampling);
    cmd->add_option("--body-gap-m", s.body_gap_m, "Skip goals closer than this to the body, metres")
        ->capture_default_str()
        ->group(sampling);
    cmd->add_option("--min-travel-m", s.min_travel_m,
                    "Skip goals closer than this to the standing palm, metres")
        ->capture_default_str()
        ->group(sampling);
    cmd->add_option("--twist-range-deg", s.twist_range_deg,
                    "Random hand twist about the fingers, degrees")
        ->capture_default_str()
        ->group(sampling);
    cmd->add_option("--wrist-range-fraction", s.wrist_range_fraction,
                    "Random wrist flexion/deviation as a fraction of the joint ranges")
        ->capture_default_str()
        ->group(sampling);
    cmd->add_option("--validation-fraction", s.validation_fraction,
                    "Share of motions in the validation split")
        ->capture_default_str()
        ->group(sampling);
    auto* generation = "Generation";
    cmd->add_option("--fps", g.fps, "Dense frame rate, frames/s")
        ->capture_default_str()
        ->group(generation);
    cmd->add_option("--clearance-margin-m", g.clearance_margin_m,
                    "Self-collision clearance every frame keeps, metres")
        ->capture_default_str()
        ->group(generation);
    cmd->add_option("--position-tolerance-m", g.position_tolerance_m,
                    "Accept: final palm within this of the goal, metres")
        ->capture_default_str()
        ->group(generation);
    cmd->add_option("--rotation-tolerance-deg", o->rotation_tolerance_deg,
                    "Accept: final hand rotation error, degrees")
        ->capture_default_str()
        ->group(generation);
    cmd->add_option(
           "--max-speed-deviation", g.max_speed_deviation,
           "Accept: palm speed within this fraction of the peak of the minimum-jerk profile")
        ->capture_default_str()
        ->group(generation);
    cmd->add_option("--trunk-onset", g.trunk_onset,
                    "The trunk joins beyond this fraction of arm reach")
        ->capture_default_str()
        ->group(generation);
    cmd->add_option("--trunk-full", g.trunk_full,
                    "The trunk is fully free beyond this fraction of arm reach")
        ->capture_default_str()
        ->group(generation);
    cmd->callback([o] { run_generate(*o); });
}

}  // namespace reachdb::cli
