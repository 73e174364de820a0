#include "core/generate/batch.hpp"

#include <catch2/catch.hpp>

using namespace reachdb;

TEST_CASE("a batch is the same bytes whatever the thread count", "[generate][batch]") {
    BatchOptions o;
    o.seed = 21;
    o.first_index = 100;
    o.count = 48;
    o.threads = 1;
    const auto one = generate_batch(o);
    o.threads = 3;
    const auto three = generate_batch(o);
    REQUIRE(one.ok());
    REQUIRE(three.ok());
    REQUIRE(one->size() == three->size());
    int accepted = 0, planned = 0;
    for (std::size_t i = 0; i < one->size(); ++i) {
        const BatchItem& a = (*one)[i];
        const BatchItem& b = (*three)[i];
        CHECK(a.index == 100 + i);
        CHECK(a.index == b.index);
        CHECK(a.validation == b.validation);
        REQUIRE(a.outcome.accepted() == b.outcome.accepted());
        if (!a.outcome.accepted()) {
            CHECK(a.outcome.rejected().reason == b.outcome.rejected().reason);
            continue;
        }
        ++accepted;
        planned += a.outcome.path_kind == PathKind::kPlanned;
        CHECK(a.outcome.motion().keyframes == b.outcome.motion().keyframes);
        CHECK(a.outcome.motion().frames == b.outcome.motion().frames);
    }
    CHECK(accepted > 24);
}

TEST_CASE("bad batch options are errors", "[generate][batch]") {
    BatchOptions o;
    o.threads = -2;
    const auto r = generate_batch(o);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message, Catch::Contains("thread count -2"));
}
