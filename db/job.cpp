#include "db/job.hpp"

#include <algorithm>
#include <cassert>

#include "core/text.hpp"

namespace reachdb::db {

namespace {
// The job of a key, nullopt when there is none.
Result<std::optional<Job>> find_job(Library& library, std::string_view key) {
    REACHDB_ASSIGN_OR_RETURN(Statement * find,
                             library.cached("SELECT id, item_count FROM jobs WHERE key = ?1"));
    find->bind(1, key);
    REACHDB_ASSIGN_OR_RETURN(const bool found, find->step());
    std::optional<Job> job;
    if (found) job = Job{find->column_int(0), std::string(key), find->column_int(1)};
    find->reset();
    return job;
}
}  // namespace

Result<Job> open_job(Library& library, std::string_view key, int64_t item_count,
                     std::string_view description) {
    if (key.empty()) return Error{"job key is empty: it must name the command and its options"};
    if (item_count < 0) return Error{cat("job item count ", item_count, " is negative")};
    REACHDB_ASSIGN_OR_RETURN(std::optional<Job> job, find_job(library, key));
    if (!job) {
        REACHDB_ASSIGN_OR_RETURN(
            Statement * ins,
            library.cached("INSERT INTO jobs (key, description, item_count, created_at) "
                           "VALUES (?1, ?2, ?3, ?4)"));
        ins->bind(1, key);
        ins->bind(2, description);
        ins->bind(3, item_count);
        ins->bind(4, utc_timestamp());
        const Status inserted = ins->run();
        if (inserted.ok())
            return Job{library.connection().last_insert_rowid(), std::string(key), item_count};
        if (ins->last_error_code() != SQLITE_CONSTRAINT_UNIQUE) return inserted.error();
        // Another run of the same command created the job since the lookup.
        REACHDB_ASSIGN_OR_RETURN(job, find_job(library, key));
        if (!job) return Error{cat("job '", key, "' is neither found nor created")};
    }
    if (job->item_count != item_count)
        return Error{
            cat("job '", key, "' was started with ", job->item_count, " items, not ", item_count)};
    return *job;
}

RemainingItems::RemainingItems(std::vector<ItemRange> runs) : runs_(std::move(runs)) {
    for (const ItemRange& r : runs_) count_ += r.size();
}

ItemRange RemainingItems::take(int64_t max_items) {
    assert(max_items >= 1);
    while (next_run_ < runs_.size() && runs_[next_run_].empty()) ++next_run_;
    if (next_run_ == runs_.size()) return {};
    ItemRange& run = runs_[next_run_];
    const ItemRange out{run.first, std::min(run.end, run.first + max_items)};
    run.first = out.end;
    count_ -= out.size();
    return out;
}

Result<RemainingItems> remaining_items(Library& library, const Job& job) {
    auto stmt =
        library.cached("SELECT item_index FROM job_items WHERE job_id = ?1 ORDER BY item_index");
    if (!stmt) return stmt.error();
    (*stmt)->bind(1, job.id);
    std::vector<ItemRange> runs;
    int64_t next = 0;  // the first item not known to be done
    REACHDB_TRY((*stmt)->each_row([&](Statement& s) {
        const int64_t done = s.column_int(0);
        if (next < done) runs.push_back({next, std::min(done, job.item_count)});
        next = done + 1;
    }));
    if (next < job.item_count) runs.push_back({next, job.item_count});
    return RemainingItems(std::move(runs));
}

Result<int64_t> done_item_count(Library& library, const Job& job) {
    REACHDB_ASSIGN_OR_RETURN(Statement * stmt,
                             library.cached("SELECT count(*) FROM job_items WHERE job_id = ?1"));
    stmt->bind(1, job.id);
    REACHDB_ASSIGN_OR_RETURN(const std::optional<int64_t> n, stmt->first_int());
    return n.value_or(0);
}

Status mark_items_done(Library& library, const JobItems& job_items) {
    if (!job_items.job) return {};
    const Job& job = *job_items.job;
    REACHDB_ASSIGN_OR_RETURN(
        Statement * ins,
        library.cached("INSERT INTO job_items (job_id, item_index) VALUES (?1, ?2)"));
    for (int64_t item : job_items.items) {
        if (item < 0 || item >= job.item_count)
            return Error{cat("job '", job.key, "' item ", item, " is out of range: valid is 0 to ",
                             job.item_count - 1)};
        ins->bind(1, job.id);
        ins->bind(2, item);
        if (auto s = ins->run(); !s) {
            if (ins->last_error_code() != SQLITE_CONSTRAINT_PRIMARYKEY) return s;
            return busy_error(cat("another run of this job is writing to library '", library.path(),
                                  "' (it has done item ", item, " of job ", job.id,
                                  "): try again when it has finished; a re-run resumes"));
        }
    }
    return {};
}

Result<std::vector<JobProgress>> list_jobs(Library& library) {
    REACHDB_ASSIGN_OR_RETURN(
        Statement stmt,
        library.connection().prepare(
            "SELECT j.id, j.key, j.item_count, (SELECT count(*) FROM job_items i WHERE i.job_id = "
            "j.id) FROM jobs j ORDER BY j.id"));
    std::vector<JobProgress> out;
    REACHDB_TRY(stmt.each_row([&](Statement& s) {
        out.push_back({{s.column_int(0), s.column_text(1), s.column_int(2)}, s.column_int(3)});
    }));
    return out;
}

Result<std::map<std::string, int64_t>> job_rejections(Library& library, const Job& job) {
    REACHDB_ASSIGN_OR_RETURN(
        Statement * stmt,
        library.cached("SELECT reason, count FROM job_rejections WHERE job_id = ?1"));
    stmt->bind(1, job.id);
    std::map<std::string, int64_t> out;
    REACHDB_TRY(stmt->each_row([&](Statement& s) { out[s.column_text(0)] += s.column_int(1); }));
    stmt->reset();
    return out;
}

Status add_job_rejections(Library& library, const Job& job, std::string_view reason,
                          int64_t count) {
    if (count < 0) return Error{cat("rejection count ", count, " is negative")};
    REACHDB_ASSIGN_OR_RETURN(
        Statement * up,
        library.cached("INSERT INTO job_rejections (job_id, reason, count) VALUES (?1, ?2, ?3) "
                       "ON CONFLICT (job_id, reason) DO UPDATE SET count = count + "
                       "excluded.count"));
    up->bind(1, job.id);
    up->bind(2, reason);
    up->bind(3, count);
    return up->run();
}

}  // namespace reachdb::db
