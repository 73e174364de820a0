#include "db/job.hpp"

#include "core/text.hpp"

namespace reachdb::db {

Result<Job> open_job(Library& library, std::string_view key, int64_t item_count,
                     std::string_view description) {
    if (key.empty()) return Error{"job key is empty: it must name the command and its options"};
    if (item_count < 0) return Error{cat("job item count ", item_count, " is negative")};
    auto find = library.cached("SELECT id, item_count FROM jobs WHERE key = ?1");
    if (!find) return find.error();
    (*find)->bind(1, key);
    auto row = (*find)->step();
    if (!row) return row.error();
    if (*row) {
        Job job{(*find)->column_int(0), std::string(key), (*find)->column_int(1)};
        (*find)->reset();
        if (job.item_count != item_count)
            return Error{cat("job '", key, "' was started with ", job.item_count, " items, not ",
                             item_count)};
        return job;
    }
    (*find)->reset();
    auto ins = library.cached(
        "INSERT INTO jobs (key, description, item_count, created_at) VALUES (?1, ?2, ?3, ?4)");
    if (!ins) return ins.error();
    (*ins)->bind(1, key);
    (*ins)->bind(2, description);
    (*ins)->bind(3, item_count);
    (*ins)->bind(4, utc_timestamp());
    REACHDB_TRY((*ins)->run());
    return Job{library.connection().last_insert_rowid(), std::string(key), item_count};
}

Result<std::vector<int64_t>> remaining_items(Library& library, const Job& job) {
    auto stmt =
        library.cached("SELECT item_index FROM job_items WHERE job_id = ?1 ORDER BY item_index");
    if (!stmt) return stmt.error();
    (*stmt)->bind(1, job.id);
    std::vector<int64_t> remaining;
    int64_t next = 0;
    REACHDB_TRY((*stmt)->each_row([&](Statement& s) {
        const int64_t done = s.column_int(0);
        for (; next < done && next < job.item_count; ++next) remaining.push_back(next);
        next = done + 1;
    }));
    for (; next < job.item_count; ++next) remaining.push_back(next);
    return remaining;
}

Result<int64_t> done_item_count(Library& library, const Job& job) {
    auto stmt = library.cached("SELECT count(*) FROM job_items WHERE job_id = ?1");
    if (!stmt) return stmt.error();
    (*stmt)->bind(1, job.id);
    auto row = (*stmt)->step();
    if (!row) return row.error();
    const int64_t n = (*stmt)->column_int(0);
    (*stmt)->reset();
    return n;
}

Status mark_items_done(Library& library, const JobItems& job_items) {
    if (!job_items.job) return {};
    const Job& job = *job_items.job;
    auto ins = library.cached("INSERT INTO job_items (job_id, item_index) VALUES (?1, ?2)");
    if (!ins) return ins.error();
    for (int64_t item : job_items.items) {
        if (item < 0 || item >= job.item_count)
            return Error{cat("job '", job.key, "' item ", item, " is out of range: valid is 0 to ",
                             job.item_count - 1)};
        (*ins)->bind(1, job.id);
        (*ins)->bind(2, item);
        if (auto s = (*ins)->run(); !s)
            return Error{
                cat("job '", job.key, "' item ", item, " is already done: ", s.error().message)};
    }
    return {};
}

}  // namespace reachdb::db
