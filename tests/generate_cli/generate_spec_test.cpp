#include "cli/generate_spec.hpp"

#include <catch2/catch.hpp>

#include "cli/commands.hpp"

namespace reachdb::cli {

namespace {
GenerateSpec spec_of(std::uint64_t count, const std::string& shard,
                     const std::string& heights = "1.5:2.0:0.1") {
    return make_generate_spec(count, 7, shard, heights, "0.8:2.0", "0.285:1.10", 0.5, {}, {});
}
}  // namespace

TEST_CASE("shards are disjoint contiguous ranges covering every index", "[generate_cli][shard]") {
    for (std::uint64_t count : {1u, 7u, 600u, 1001u}) {
        for (std::uint64_t n : {1u, 2u, 3u, 8u}) {
            std::uint64_t next = 0;
            for (std::uint64_t k = 0; k < n; ++k) {
                const GenerateSpec s = spec_of(count, std::to_string(k) + "/" + std::to_string(n));
                CHECK(s.shard_first() == next);
                CHECK(s.shard_end() >= s.shard_first());
                next = s.shard_end();
            }
            CHECK(next == count);
        }
    }
}

TEST_CASE("the config names what decides the rows, not the shard", "[generate_cli][config]") {
    const GenerateSpec a = spec_of(600, "0/1"), b = spec_of(600, "2/5");
    CHECK(a.config_json() == b.config_json());
    CHECK(a.sweep_name() == b.sweep_name());
    CHECK(a.sweep_name().size() == 9 + 12);
    const GenerateSpec c = spec_of(600, "0/1", "1.5:2.0:0.05");
    CHECK(a.config_json() != c.config_json());
    CHECK(a.config_json().find("\"height_step_m\":0.1") != std::string::npos);
}

TEST_CASE("the paper's sampling is the default", "[generate_cli][config]") {
    const GenerateSpec s = spec_of(10, "0/1");
    CHECK(s.sampling.min_height_m == 1.5);
    CHECK(s.sampling.max_height_m == 2.0);
    CHECK(s.sampling.height_step_m == 0.1);
    CHECK(s.sampling.min_velocity_mps == 0.8);
    CHECK(s.sampling.max_velocity_mps == 2.0);
    CHECK(s.sampling.hands == HandChoice::kRight);
}

TEST_CASE("the hand is part of the config and the job key", "[generate_cli][config]") {
    const GenerateSpec right = spec_of(10, "0/1");
    SamplingOptions both;
    both.hands = HandChoice::kBoth;
    const GenerateSpec b =
        make_generate_spec(10, 7, "0/1", "1.5:2.0:0.1", "0.8:2.0", "0.285:1.10", 0.5, both, {});
    CHECK(right.config_json().find("\"hand\":\"right\"") != std::string::npos);
    CHECK(b.config_json().find("\"hand\":\"both\"") != std::string::npos);
    CHECK(right.sweep_name() != b.sweep_name());
}

TEST_CASE("bad options are usage errors", "[generate_cli][options]") {
    CHECK_THROWS_AS(spec_of(0, "0/1"), CommandFailed);
    CHECK_THROWS_AS(spec_of(10, "3/2"), CommandFailed);
    CHECK_THROWS_AS(spec_of(10, "1/0"), CommandFailed);
    CHECK_THROWS_AS(spec_of(10, "-1/2"), CommandFailed);
    CHECK_THROWS_AS(spec_of(10, "1"), CommandFailed);
    CHECK_THROWS_AS(spec_of(10, "0/1", "1.5:3:0.1"), CommandFailed);
    CHECK_THROWS_AS(spec_of(10, "0/1", "1.5:inf"), CommandFailed);
    CHECK_THROWS_AS(spec_of(10, "0/1", "1.5:2:0.1:4"), CommandFailed);
    CHECK_THROWS_AS(spec_of(10, "0/1", "1.5:x"), CommandFailed);
}

}  // namespace reachdb::cli
