#include "core/generate/batch.hpp"

#include <atomic>
#include <map>
#include <memory>
#include <thread>

#include "core/mirror.hpp"
#include "core/text.hpp"

namespace reachdb {

namespace {
constexpr std::uint64_t kPlannerStream = 3;
constexpr std::uint64_t kMaxBatch = 100'000'000;  // beyond this, memory runs out first
}  // namespace

Status BatchOptions::validate() const {
    if (count > kMaxBatch)
        return Error{cat("batch count ", count, " is too large: valid is up to ", kMaxBatch)};
    if (threads < 0 || threads > 1024)
        return Error{cat("thread count ", threads, " is out of range: valid is 0 (all) to 1024")};
    REACHDB_TRY(sampling.validate());
    REACHDB_TRY(generate.validate());
    return {};
}

Result<std::vector<BatchItem>> generate_batch(const BatchOptions& o) {
    REACHDB_TRY(o.validate());
    std::vector<BatchItem> items(o.count);
    const int threads =
        o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());
    std::atomic<std::uint64_t> next{0};
    auto work = [&] {
        // Bodies depend only on the height: built once per thread and height.
        std::map<double, std::unique_ptr<ReachBody>> bodies;
        for (std::uint64_t k; (k = next.fetch_add(1)) < o.count;) {
            BatchItem& item = items[k];
            item.index = o.first_index + k;
            const ReachParams right = sample_reach(o.seed, item.index, o.sampling);
            item.hand = sample_hand(o.seed, item.index, o.sampling.hands);
            item.validation = is_validation(o.seed, item.index, o.sampling.validation_fraction);
            auto& body = bodies[right.height_m];
            if (!body)
                body = std::make_unique<ReachBody>(
                    *make_reach_body(right.height_m, o.generate.pelvis));
            item.outcome = generate_reach(*body, right, o.generate,
                                          motion_seed(o.seed, item.index, kPlannerStream));
            item.params = right;
            if (item.hand == Hand::kLeft) {
                item.params = mirror_params(right);
                if (item.outcome.accepted())
                    item.outcome.result = mirror_motion(item.outcome.motion());
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    return items;
}

}  // namespace reachdb
