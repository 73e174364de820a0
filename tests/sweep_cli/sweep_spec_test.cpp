#include "cli/sweep_spec.hpp"

#include <catch2/catch.hpp>
#include <set>

#include "cli/commands.hpp"
#include "core/text.hpp"

using namespace reachdb;
using namespace reachdb::cli;

namespace {
SweepOptions grid_options() {
    SweepOptions o;
    o.heights = "1.5:2.0:0.1";
    o.velocities = "0.8,1.2";
    o.goal_x = "-0.3";
    o.goal_y = "1.0:1.2:0.1";
    o.goal_z = "0.4";
    return o;
}
}  // namespace

TEST_CASE("a grid is the product of its axes, heights outermost", "[cli][sweep]") {
    const SweepSpec s = make_sweep_spec(grid_options());
    REQUIRE(s.item_count() == 6 * 2 * 3);
    // Grid values equal the typed decimals, not their accumulated sums.
    CHECK(s.heights.values == std::vector<double>{1.5, 1.6, 1.7, 1.8, 1.9, 2.0});
    CHECK(s.goal_y.values == std::vector<double>{1.0, 1.1, 1.2});
    WorkspaceCache cache;
    const ReachParams first = s.request(0, cache), second = s.request(1, cache),
                      last = s.request(35, cache);
    CHECK(first.height_m == 1.5);
    CHECK(first.velocity_mps == 0.8);
    CHECK(first.goal_ws.y() == 1.0);
    CHECK(second.goal_ws.y() == 1.1);  // innermost axis first
    CHECK(last.height_m == 2.0);
    CHECK(last.velocity_mps == 1.2);
    CHECK(last.goal_ws.y() == 1.2);
    std::set<std::tuple<double, double, double>> seen;
    for (std::uint64_t i = 0; i < s.item_count(); ++i) {
        const ReachParams p = s.request(i, cache);
        seen.insert({p.height_m, p.velocity_mps, p.goal_ws.y()});
        CHECK(std::abs(p.goal_rot.norm() - 1) < 1e-12);
    }
    CHECK(seen.size() == s.item_count());
}

TEST_CASE("the natural rotation points the fingers from the shoulder to the goal", "[cli][sweep]") {
    const ReachWorkspace ws = *make_reach_workspace(1.8);
    const Vec3 goal = ws.shoulder_ws + Vec3(0, 0, 0.5);  // straight ahead
    const Quat q = ws.natural_rotation(goal);
    // The hand's fingers are its -X axis; the wrist's mid-range bend tilts them a little.
    const Vec3 fingers = q * Vec3(-1, 0, 0);
    CHECK(fingers.z() > 0.8);
    const Vec3 thumb = q * Vec3(0, 0, 1);
    CHECK(thumb.y() > 0.5);
    CHECK(ws.contains(goal));
    CHECK_FALSE(ws.contains(ws.shoulder_ws + Vec3(0, 0, 2.0)));  // beyond any lean
    CHECK_FALSE(ws.contains(ws.palm_ws));                        // no travel
}

TEST_CASE("random draws are seeded and stay in their bounds", "[cli][sweep]") {
    SweepOptions o;
    o.heights = "1.6:1.9";
    o.velocities = "0.8,1.6";
    o.random = 50;
    o.seed = 4;
    const SweepSpec s = make_sweep_spec(o);
    CHECK(s.workspace_goals);
    REQUIRE(s.item_count() == 50);
    WorkspaceCache cache;
    for (std::uint64_t i = 0; i < 50; ++i) {
        const ReachParams p = s.request(i, cache);
        CHECK(p.height_m >= 1.6);
        CHECK(p.height_m <= 1.9);
        CHECK((p.velocity_mps == 0.8 || p.velocity_mps == 1.6));
        CHECK(cache.at(p.height_m).contains(p.goal_ws));
        const ReachParams again = s.request(i, cache);
        CHECK(again.goal_ws == p.goal_ws);
    }
    o.seed = 5;
    CHECK(make_sweep_spec(o).request(0, cache).height_m != s.request(0, cache).height_m);
    o.goal_rot = "sampled";
    CHECK(make_sweep_spec(o).rotation == SweepSpec::Rotation::kSampled);
}

TEST_CASE("the sweep config is canonical and names the sweep", "[cli][sweep]") {
    SweepOptions a = grid_options(), b = grid_options();
    b.heights = "1.50:2.00:0.10";  // the same values, typed otherwise
    SweepSpec sa = make_sweep_spec(a), sb = make_sweep_spec(b);
    CHECK(sa.config_json() == sb.config_json());
    CHECK(sa.default_name() == sb.default_name());
    CHECK(sa.default_name().rfind("sweep-", 0) == 0);
    sb.model_sha256 = "ab";
    CHECK(sa.config_json() != sb.config_json());
    b.fps = 60;
    CHECK(make_sweep_spec(b).config_json() != sa.config_json());
}

TEST_CASE("sweep shards are contiguous slices of the items, keyed apart", "[cli][sweep][shard]") {
    SweepOptions o = grid_options();  // 36 items
    const std::string config = make_sweep_spec(o).config_json();
    CHECK(make_sweep_spec(o).job_key() == config);  // unsharded: the key before shards
    std::uint64_t next = 0;
    for (int k = 0; k < 5; ++k) {
        o.shard = cat(k, "/5");
        const SweepSpec s = make_sweep_spec(o);
        CHECK(s.config_json() == config);  // the shard is not in the config (one sweep row)
        CHECK(s.job_key() == cat(config, " shard ", k, "/5"));
        CHECK(s.shard_first() == next);
        next = s.shard_end();
    }
    CHECK(next == 36);
}

TEST_CASE("bad sweep specs are refused naming the value", "[cli][sweep]") {
    auto error = [](auto change) {
        SweepOptions o = grid_options();
        change(o);
        try {
            make_sweep_spec(o);
        } catch (const CommandFailed& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    CHECK(error([](SweepOptions& o) { o.heights = "1.5:1.8:0"; }) ==
          "--heights '1.5:1.8:0' is invalid: STEP 0 must be above 0");
    CHECK(error([](SweepOptions& o) { o.heights = "1.5:1.8:-0.1"; }) ==
          "--heights '1.5:1.8:-0.1' is invalid: STEP -0.1 must be above 0");
    CHECK(error([](SweepOptions& o) { o.goal_x = "x"; }) == "--goal-x 'x': 'x' is not a number");
    CHECK(error([](SweepOptions& o) { o.goal_x = "0.1,"; }) ==
          "--goal-x '0.1,': '' is not a number");
    CHECK(error([](SweepOptions& o) { o.heights = "1.3"; }) ==
          "--heights value 1.3 is out of range: valid is 1.4 to 2.1 m");
    CHECK(error([](SweepOptions& o) { o.velocities = "-1"; }) ==
          "--velocities value -1 is out of range: valid is above 0 to 5 m/s");
    CHECK(error([](SweepOptions& o) { o.goal_z = "4"; }) ==
          "--goal-z value 4 is out of range: valid is -3 to 3 m");
    CHECK(error([](SweepOptions& o) { o.goal_rot = "sampled"; }) ==
          "--goal-rot sampled needs --random draws with goals from the workspace (no "
          "--goal-x/y/z): valid "
          "otherwise are natural or W,X,Y,Z;...");
    CHECK(error([](SweepOptions& o) { o.goal_rot = "1,0,0"; }) ==
          "--goal-rot '1,0,0' is invalid: valid is W,X,Y,Z, a unit quaternion");
    CHECK(error([](SweepOptions& o) { o.fps = 0; }) ==
          "--fps 0 is out of range: valid is above 0 to 1000 frames/s");
    CHECK(error([](SweepOptions& o) { o.random = -2; }) ==
          "--random -2 is invalid: valid is at least 1 draw");
    CHECK(error([](SweepOptions& o) { o.shard = "3/2"; }) ==
          "--shard '3/2' is invalid: valid is K/N with 0 <= K < N <= 1000000");
    CHECK(error([](SweepOptions& o) { o.shard = "1"; }) ==
          "--shard '1' is invalid: valid is K/N with 0 <= K < N <= 1000000");
    CHECK(error([](SweepOptions& o) { o.heights = "1:2:3:4"; }) ==
          "--heights '1:2:3:4' is invalid: valid is MIN:MAX:STEP, A,B,C or one value");
    CHECK(error([](SweepOptions& o) { o.goal_x = "-1:1:0.0000001"; }) ==
          "--goal-x '-1:1:0.0000001' has 2e+07 values: valid is at most 1000000 per parameter");
    CHECK(error([](SweepOptions& o) {
              o.goal_x = "-0.5:0.5:0.01", o.goal_y = "0:1:0.01", o.goal_z = "0:1:0.1";
          }) == "the sweep has 1346532 motions, more than 100000: check the steps, or pass --yes");
    CHECK(error([](SweepOptions& o) {
              o.goal_x = "-0.5:0.5:0.01", o.goal_y = "0:1:0.01", o.goal_z = "0:1:0.1", o.yes = true;
          }) == "accepted");
}
