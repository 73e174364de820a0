#pragma once
// Resumable long writers (generation, sweeps). A job is keyed by the
// command's identity: a canonical string of everything that decides its
// output (command, options, seed), so re-running the same command finds the
// same job. Its work is items 0..item_count-1; an item is marked done in the
// same transaction that commits its rows, so after a crash or kill the job
// knows exactly which items remain, and a deterministic generator (item i
// seeded from the job seed and i) re-run over them produces the same rows as
// an uninterrupted run.
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "db/library.hpp"

namespace reachdb::db {

struct Job {
    int64_t id = 0;
    std::string key;
    int64_t item_count = 0;
};

// The job for a key, created on first use. A later call with the same key
// and a different item_count is an error: the command's identity is wrong.
Result<Job> open_job(Library& library, std::string_view key, int64_t item_count,
                     std::string_view description = "");

// Consecutive items [first, end).
struct ItemRange {
    int64_t first = 0, end = 0;
    int64_t size() const { return end - first; }
    bool empty() const { return end <= first; }
};

// The items not yet done, as ascending runs of consecutive items: memory
// grows with the gaps the done items leave, not with item_count (a job of
// 10^12 items starts at once).
class RemainingItems {
  public:
    explicit RemainingItems(std::vector<ItemRange> runs);
    int64_t count() const { return count_; }  // items left, in all
    // The next at most max_items consecutive items (max_items >= 1); empty when none is left.
    ItemRange take(int64_t max_items);

  private:
    std::vector<ItemRange> runs_;
    size_t next_run_ = 0;
    int64_t count_ = 0;
};

Result<RemainingItems> remaining_items(Library& library, const Job& job);
Result<int64_t> done_item_count(Library& library, const Job& job);

// Items of a job to mark done with a batch; empty when no job.
struct JobItems {
    const Job* job = nullptr;
    std::span<const int64_t> items;
};

// Mark items done inside the caller's WriteTransaction. An item out of
// range or already done is an error (the batch then rolls back).
Status mark_items_done(Library& library, const JobItems& job_items);

// Every job with how many of its items are done, by id.
struct JobProgress {
    Job job;
    int64_t done_count = 0;
};
Result<std::vector<JobProgress>> list_jobs(Library& library);

// Generate jobs count the indices they rejected, by reason
// (reject_reason_name), in the transactions that mark those items done.
Result<std::map<std::string, int64_t>> job_rejections(Library& library, const Job& job);
// Add count to the job's count for reason, inside the caller's transaction.
Status add_job_rejections(Library& library, const Job& job, std::string_view reason, int64_t count);

}  // namespace reachdb::db
