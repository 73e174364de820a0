// reachdb merge: the shard files of `reachdb generate --shard K/N` and
// `reachdb sweep --shard K/N` into one library with the rows a single-machine
// run makes: motions in index order (so the same ids), skeletons and models
// created in that order (the same ids), frame BLOBs copied bit for bit, and
// the finished job with its rejection counts, so re-running the unsharded
// command on the result does nothing.
// Atomic: the output appears whole when the merge succeeds, or not at all.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include "cli/commands.hpp"
#include "cli/new_library_guard.hpp"
#include "cli/result_output.hpp"
#include "cli/shard_option.hpp"
#include "core/text.hpp"
#include "db/catalog.hpp"
#include "db/job.hpp"
#include "db/library.hpp"
#include "db/library_check.hpp"
#include "db/motion_store.hpp"
#include "db/provenance.hpp"
#include "exporters/owned_temp.hpp"

namespace reachdb::cli {

namespace {

// Motions per write transaction.
constexpr size_t kMergeBatch = 512;
constexpr std::string_view kShardMark = " shard ";

struct MergeCli {
    std::string out;
    std::vector<std::string> parts;
    bool json = false;
};

struct Entry {
    std::string sweep;
    int64_t gen_index;
    size_t part;
    int64_t id;
};

struct SweepInfo {
    std::string description, config;
    std::string command;             // of the jobs found: "generate" or "sweep"
    std::set<uint64_t> shards_seen;  // K of each K/N job found
    uint64_t shard_count = 0;
    int64_t item_total = 0;
    std::map<std::string, int64_t> rejections;
};

// A job of generate or sweep, from its key: the config JSON, then " shard K/N"
// (generate: always; sweep: for a shard, the unsharded key is the config alone).
struct ShardJob {
    std::string command, config;
    Shard shard;
};
std::optional<ShardJob> shard_job(const std::string& key) {
    ShardJob j;
    for (const char* command : {"generate", "sweep"})
        if (key.starts_with(cat("{\"command\":\"", command, "\""))) j.command = command;
    if (j.command.empty()) return std::nullopt;
    const size_t mark = key.rfind(kShardMark);
    if (mark == std::string::npos) {
        if (j.command != "sweep") return std::nullopt;
        j.config = key;
        return j;
    }
    unsigned long long k = 0, n = 0;
    if (std::sscanf(key.c_str() + mark + kShardMark.size(), "%llu/%llu", &k, &n) != 2 || n == 0)
        return std::nullopt;
    j.config = key.substr(0, mark);
    j.shard = {k, n};
    return j;
}

// The finished single-run job merge leaves, keyed and described as the
// unsharded command writes it.
db::Job open_single_run_job(db::Library& out, const std::string& name, const SweepInfo& info) {
    if (info.command == "sweep")
        return unwrap(db::open_job(out, info.config, info.item_total, name));
    return unwrap(db::open_job(out, cat(info.config, kShardMark, "0/1"), info.item_total,
                               cat(name, kShardMark, "0/1")));
}

// The value of a library read, or stop with its error naming the library.
template <class T>
T unwrap_from(db::Library& lib, Result<T> r) {
    if (!r) fail(Error{cat(lib.path(), ": ", r.error().message), r.error().kind});
    return std::move(r).value();
}

// Every motion's frames as `reachdb check` judges them (db::pose_frames_problem),
// before anything is written: a damaged shard refuses the merge with a count.
void check_frames(std::vector<db::Library>& parts, const std::vector<std::string>& names,
                  const std::vector<Entry>& entries) {
    int64_t bad = 0;
    std::string first;
    for (const Entry& e : entries) {
        auto m = db::read_motion(parts[e.part], e.id);
        if (!m) fail(Error{cat(names[e.part], ": ", m.error().message), m.error().kind});
        const Motion& motion = m->record.motion;
        auto problem = db::pose_frames_problem(motion.keyframes, "keyframe");
        if (!problem) problem = db::pose_frames_problem(motion.frames, "frame");
        if (problem && bad++ == 0)
            first = cat(names[e.part], " motion ", e.id, ": ", problem->line);
    }
    if (bad > 0)
        fail(corrupt_error(cat(bad, " of ", entries.size(),
                               " motions fail the frame check of `reachdb check` (first: ", first,
                               "): nothing merged")));
}

void run_merge(const MergeCli& cli) {
    namespace fs = std::filesystem;
    const fs::path out_path = fs::weakly_canonical(cli.out);
    std::vector<db::Library> parts;
    for (const std::string& p : cli.parts) {
        if (fs::weakly_canonical(p) == out_path)
            fail(Error{cat("part '", p, "' is the output file: merge writes a new library")});
        auto lib = unwrap(db::Library::open(p, {.access = db::Access::kReadOnly}));
        parts.push_back(std::move(lib));
    }

    std::map<std::string, SweepInfo> sweeps;
    std::vector<Entry> entries;
    for (size_t k = 0; k < parts.size(); ++k) {
        db::Library& lib = parts[k];
        for (db::SweepRecord& sweep : unwrap_from(lib, db::list_sweeps(lib))) {
            SweepInfo& info = sweeps[sweep.name];
            if (!info.config.empty() && info.config != sweep.config_json)
                fail(Error{cat(lib.path(), ": sweep ", sweep.name,
                               " has another configuration than in the other parts: merge takes "
                               "the shards of one run")});
            info.description = std::move(sweep.description);
            info.config = std::move(sweep.config_json);
        }
        for (const db::MotionOrigin& o : unwrap_from(lib, db::motion_origins(lib))) {
            if (!o.gen_index || !o.sweep)
                fail(Error{cat(lib.path(), ": motion ", o.id,
                               " is not from reachdb generate or sweep (no sweep or index): merge "
                               "takes their shards only")});
            entries.push_back({*o.sweep, *o.gen_index, k, o.id});
        }
        // The jobs that made the shard: all must be finished.
        for (const db::JobProgress& p : unwrap_from(lib, db::list_jobs(lib))) {
            const std::optional<ShardJob> job = shard_job(p.job.key);
            if (!job) continue;
            if (p.done_count != p.job.item_count)
                fail(Error{cat(lib.path(), ": ", job->command, " job ", p.job.id,
                               " is unfinished (", p.done_count, " of ", p.job.item_count,
                               " items): re-run its command to finish it first")});
            SweepInfo* info = nullptr;
            for (auto& [name, i] : sweeps)
                if (i.config == job->config) info = &i;
            if (!info) continue;
            const Shard& shard = job->shard;
            if (info->shard_count != 0 && info->shard_count != shard.count)
                fail(Error{cat(lib.path(), ": shard ", shard.text(),
                               " does not match the other parts' ", info->shard_count, " shards")});
            info->shard_count = shard.count;
            info->command = job->command;
            if (!info->shards_seen.insert(shard.index).second)
                fail(Error{cat(lib.path(), ": shard ", shard.text(), " is given twice")});
            info->item_total += p.job.item_count;
            for (const auto& [reason, count] : unwrap_from(lib, db::job_rejections(lib, p.job)))
                info->rejections[reason] += count;
        }
    }
    for (const auto& [name, info] : sweeps)
        if (info.shard_count == 0 || info.shards_seen.size() != info.shard_count)
            fail(Error{cat("sweep ", name, ": ", info.shards_seen.size(), " of ",
                           info.shard_count == 0 ? std::string("?") : cat(info.shard_count),
                           " shards given: merge needs every shard")});

    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
        return std::tie(a.sweep, a.gen_index) < std::tie(b.sweep, b.gen_index);
    });
    for (size_t i = 1; i < entries.size(); ++i)
        if (entries[i].sweep == entries[i - 1].sweep &&
            entries[i].gen_index == entries[i - 1].gen_index)
            fail(Error{cat("motion index ", entries[i].gen_index, " of sweep ", entries[i].sweep,
                           " is in both ", cli.parts[entries[i - 1].part], " and ",
                           cli.parts[entries[i].part])});

    check_frames(parts, cli.parts, entries);

    if (fs::exists(out_path)) {
        auto existing_lib = unwrap(db::Library::open(cli.out, {.access = db::Access::kReadOnly}));
        auto existing = unwrap(db::motion_count(existing_lib));
        if (existing != 0)
            fail(Error{cat("output '", cli.out, "' already holds ", existing,
                           " motions: merge writes a new or empty library")});
    }
    // Written beside the output under a name of this process and renamed over
    // it at the end: a killed merge leaves no partial library at the output,
    // and the next merge into it removes the killed one's file.
    const fs::path folder = out_path.parent_path();
    const std::string temp_prefix = cat(".", out_path.filename().string(), ".merge-");
    std::error_code ec;
    for (const fs::path& stale : find_owned_temps(folder, temp_prefix).stale) fs::remove(stale, ec);
    const fs::path temp_path = folder / owned_temp_name(temp_prefix);
    NewLibraryGuard temp_guard(temp_path);
    std::optional<db::Library> out_lib;
    out_lib.emplace(unwrap(db::Library::open(temp_path, {.access = db::Access::kCreate})));
    db::Library& out = *out_lib;
    std::map<std::string, int64_t> sweep_ids;
    for (const auto& [name, info] : sweeps) {
        auto id = unwrap(db::add_sweep(out, {name, info.description, info.config}));
        sweep_ids[name] = id;
    }

    // A part's model as the output's, added when first used: in index order,
    // as a single run registers it before its first motion.
    std::map<std::pair<size_t, int64_t>, int64_t> model_ids;
    auto output_model = [&](size_t part, int64_t model_id) {
        auto [at, added] = model_ids.try_emplace({part, model_id}, 0);
        if (added)
            at->second = unwrap(db::add_model(
                out, unwrap_from(parts[part], db::read_model(parts[part], model_id))));
        return at->second;
    };
    std::vector<db::MotionRecord> batch;
    for (size_t i = 0; i < entries.size(); ++i) {
        const Entry& e = entries[i];
        auto m = db::read_motion(parts[e.part], e.id);
        if (!m) fail(Error{cat(cli.parts[e.part], ": ", m.error().message), m.error().kind});
        db::MotionRecord r = std::move(m->record);
        r.skeleton_id.reset();  // the humanoid of its height in the output
        r.sweep_id = sweep_ids.at(e.sweep);
        if (r.model_id) r.model_id = output_model(e.part, *r.model_id);
        batch.push_back(std::move(r));
        if (batch.size() == kMergeBatch || i + 1 == entries.size()) {
            unwrap(db::insert_motions(out, batch));
            batch.clear();
        }
    }

    // The unsharded job, finished, as a single run leaves it.
    int64_t rejected_total = 0;
    for (const auto& [name, info] : sweeps) {
        const db::Job job = open_single_run_job(out, name, info);
        std::vector<int64_t> items(static_cast<size_t>(info.item_total));
        for (size_t k = 0; k < items.size(); ++k) items[k] = static_cast<int64_t>(k);
        auto txn = unwrap(db::WriteTransaction::begin(out));
        check(db::mark_items_done(out, {&job, items}));
        for (const auto& [reason, count] : info.rejections) {
            check(db::add_job_rejections(out, job, reason, count));
            rejected_total += count;
        }
        check(txn.commit());
    }
    out_lib.reset();  // closed: the WAL is checkpointed into the file and removed
    for (const char* suffix : {"-wal", "-shm"}) fs::remove(out_path.string() + suffix, ec);
    fs::rename(temp_path, out_path, ec);
    if (ec)
        fail(io_error(
            cat("cannot move the merged library to '", cli.out, "' (", ec.message(), ")")));
    temp_guard.keep();
    std::cerr << "reachdb: merged " << entries.size() << " motions of " << sweeps.size() << " sweep"
              << (sweeps.size() == 1 ? "" : "s") << " from " << parts.size() << " parts into "
              << cli.out << " (" << rejected_total << " rejected indices counted)\n";
    ResultOutput result(cli.json);
    result.fields() = {{"library", cli.out},
                       {"motions", entries.size()},
                       {"sweeps", sweeps.size()},
                       {"parts", parts.size()},
                       {"rejected", rejected_total}};
    result.finish();
}

}  // namespace

void add_merge_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "merge",
        "Merge the shards of `generate --shard K/N` or `sweep --shard K/N` into one library\n"
        "A new library, identical in rows and frame bytes to a single-machine run");
    auto o = std::make_shared<MergeCli>();
    cmd->add_option("out", o->out, "Output library (new or empty)")->required();
    cmd->add_option("parts", o->parts, "Shard libraries, every shard of each run")->required();
    add_json_flag(cmd, o->json);
    cmd->callback([o] { run_merge(*o); });
}

}  // namespace reachdb::cli
