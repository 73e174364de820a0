#include "db/query.hpp"

#include <algorithm>
#include <catch2/catch.hpp>

#include "db/catalog.hpp"
#include "db/motion_store.hpp"
#include "db/sha256.hpp"
#include "tests/db/synthetic_motion.hpp"
#include "tests/db/temp_dir.hpp"

using namespace reachdb;
using namespace reachdb::db;
using reachdb::testing::random_motion;
using reachdb::testing::TempDir;

namespace {

// A library of seeded random motions, and the same records in memory to
// compute every expected answer by brute force.
struct Fixture {
    TempDir dir;
    Library lib = open();
    std::vector<MotionRecord> records;
    std::vector<int64_t> ids;
    int64_t model_id = 0, sweep_id = 0;

    Library open() {
        auto l = Library::open(dir / "library.db", {.access = Access::kCreate});
        REQUIRE(l.ok());
        return std::move(*l);
    }

    Fixture() {
        std::mt19937_64 rng(2026);
        model_id =
            *add_model(lib, {.name = "mlp", .file_sha256 = sha256_hex(std::string_view("w"))});
        sweep_id = *add_sweep(lib, {.name = "grid", .description = "", .config_json = "{}"});
        records.resize(600);
        for (size_t i = 0; i < records.size(); ++i) {
            MotionRecord& r = records[i];
            r.motion = random_motion(rng, 0);
            r.seed = static_cast<int64_t>(i);
            if (i % 3 == 1) {
                r.motion.source = MotionSource::kNetwork;
                r.model_id = model_id;
            }
            if (i % 4 == 0) r.sweep_id = sweep_id;
            if (i % 5 == 0) r.tags.push_back("left");
            if (i % 7 == 0) r.tags.push_back("slow");
            if (i % 11 == 0) r.motion.metrics.jerk_mps3 = NAN;
            if (i % 6 == 5) r.motion.hand = Hand::kLeft;
            if (r.motion.source == MotionSource::kNetwork) {
                // Residuals before post-processing: larger than after, and measured for network
                // motions only.
                r.motion.metrics.uncorrected_hand_position_error_m =
                    3 * r.motion.metrics.hand_position_error_m;
                r.motion.metrics.uncorrected_hand_rotation_error_rad =
                    2 * r.motion.metrics.hand_rotation_error_rad;
                r.motion.metrics.uncorrected_foot_slide_m = 4 * r.motion.metrics.max_foot_slide_m;
            }
        }
        ids = *insert_motions(lib, records);
    }

    template <class Pred>
    std::vector<int64_t> expected(Pred pred) const {
        std::vector<int64_t> out;
        for (size_t i = 0; i < records.size(); ++i)
            if (pred(records[i])) out.push_back(ids[i]);
        return out;
    }
};

std::vector<int64_t> ids_of(const Result<std::vector<MotionSummary>>& rows) {
    REQUIRE(rows.ok());
    std::vector<int64_t> out;
    for (const auto& r : *rows) out.push_back(r.id);
    return out;
}

bool has_tag(const MotionRecord& r, const std::string& t) {
    return std::find(r.tags.begin(), r.tags.end(), t) != r.tags.end();
}

}  // namespace

TEST_CASE("range queries over parameters and metrics", "[db][query]") {
    Fixture f;
    Query q;
    q.ranges = {{QueryField::kHeight, 1.6, 1.8}, {QueryField::kVelocity, 1.0, 1.5}};
    auto want = f.expected([](const MotionRecord& r) {
        const auto& p = r.motion.params;
        return p.height_m >= 1.6 && p.height_m <= 1.8 && p.velocity_mps >= 1.0 &&
               p.velocity_mps <= 1.5;
    });
    REQUIRE(want.size() > 10);
    CHECK(ids_of(run_query(f.lib, q)) == want);

    Query m;
    m.ranges = {{QueryField::kHandPositionError, -INFINITY, 0.01},
                {QueryField::kJerk, 10, INFINITY}};
    CHECK(ids_of(run_query(f.lib, m)) == f.expected([](const MotionRecord& r) {
        return r.motion.metrics.hand_position_error_m <= 0.01 && r.motion.metrics.jerk_mps3 >= 10;
    }));

    // Residuals before post-processing: only network motions have them.
    Query u;
    u.ranges = {{QueryField::kUncorrectedHandPositionError, -INFINITY, 0.03}};
    auto want_u = f.expected([](const MotionRecord& r) {
        return r.motion.source == MotionSource::kNetwork &&
               r.motion.metrics.uncorrected_hand_position_error_m <= 0.03;
    });
    REQUIRE(want_u.size() > 10);
    CHECK(ids_of(run_query(f.lib, u)) == want_u);
    Query ur;
    ur.ranges = {{QueryField::kUncorrectedHandRotationError, 0.1, INFINITY},
                 {QueryField::kUncorrectedFootSlide, -INFINITY, 0.02}};
    CHECK(ids_of(run_query(f.lib, ur)) == f.expected([](const MotionRecord& r) {
        const auto& m = r.motion.metrics;
        return m.uncorrected_hand_rotation_error_rad >= 0.1 && m.uncorrected_foot_slide_m <= 0.02;
    }));
    auto rows = run_query(f.lib, u);
    REQUIRE(rows.ok());
    for (const auto& row : *rows) {
        const auto& want = f.records[static_cast<size_t>(row.id - f.ids[0])].motion.metrics;
        CHECK(row.metrics.uncorrected_hand_position_error_m ==
              want.uncorrected_hand_position_error_m);
        CHECK(row.metrics.uncorrected_foot_slide_m == want.uncorrected_foot_slide_m);
    }

    Query d;
    d.ranges = {{QueryField::kDuration, 0.5, 1.5}, {QueryField::kSeed, 100, 199}};
    CHECK(ids_of(run_query(f.lib, d)).size() == 100);
}

TEST_CASE("goal inside a box", "[db][query][spatial]") {
    Fixture f;
    Query q;
    q.goal_box = GoalBox{Vec3(-0.2, 0.8, 0.1), Vec3(0.4, 1.4, 0.6)};
    auto want = f.expected([&](const MotionRecord& r) {
        const Vec3& g = r.motion.params.goal_ws;
        return (g.array() >= q.goal_box->min_ws.array()).all() &&
               (g.array() <= q.goal_box->max_ws.array()).all();
    });
    REQUIRE(want.size() > 5);
    CHECK(ids_of(run_query(f.lib, q)) == want);
}

TEST_CASE("goals within a radius, nearest first", "[db][query][spatial]") {
    Fixture f;
    const Vec3 p(0.4, 1.2, 0.5);
    Query q;
    q.goal_near = GoalNear{p, 0.3, std::nullopt};
    std::vector<std::pair<double, int64_t>> want;
    for (size_t i = 0; i < f.records.size(); ++i) {
        const double d = (f.records[i].motion.params.goal_ws - p).norm();
        if (d <= 0.3) want.emplace_back(d, f.ids[i]);
    }
    std::sort(want.begin(), want.end());
    REQUIRE(want.size() > 5);
    auto rows = run_query(f.lib, q);
    REQUIRE(rows.ok());
    REQUIRE(rows->size() == want.size());
    // Exact distances agree to double rounding of the SQL expression.
    constexpr double kDistanceEpsM = 1e-12;
    for (size_t i = 0; i < want.size(); ++i) {
        CHECK((*rows)[i].id == want[i].second);
        CHECK((*rows)[i].goal_distance_m == Approx(want[i].first).margin(kDistanceEpsM));
    }
}

TEST_CASE("k nearest goals match brute force, with and without filters", "[db][query][spatial]") {
    Fixture f;
    std::mt19937_64 rng(99);
    for (int trial = 0; trial < 20; ++trial) {
        const Vec3 p = reachdb::testing::random_goal(rng) * 1.5;  // some points outside the cloud
        const int64_t k = 1 + trial % 9;
        const bool filtered = trial % 2 == 1;
        Query q;
        q.goal_near = GoalNear{p, std::nullopt, k};
        if (filtered) q.ranges = {{QueryField::kHeight, 1.7, 1.9}};
        std::vector<std::pair<double, int64_t>> all;
        for (size_t i = 0; i < f.records.size(); ++i) {
            const double h = f.records[i].motion.params.height_m;
            if (filtered && (h < 1.7 || h > 1.9)) continue;
            all.emplace_back((f.records[i].motion.params.goal_ws - p).squaredNorm(), f.ids[i]);
        }
        std::sort(all.begin(), all.end());
        std::vector<int64_t> want;
        for (int64_t i = 0; i < k; ++i) want.push_back(all[static_cast<size_t>(i)].second);
        INFO("trial " << trial);
        CHECK(ids_of(run_query(f.lib, q)) == want);
    }
    // More than the library holds: every goal, nearest first.
    Query big;
    big.goal_near = GoalNear{Vec3(0, 1, 0), std::nullopt, 5000};
    CHECK(ids_of(run_query(f.lib, big)).size() == f.records.size());
    // Far from everything: found by the fallback scan.
    Query far;
    far.goal_near = GoalNear{Vec3(500, 0, 0), std::nullopt, 3};
    CHECK(ids_of(run_query(f.lib, far)).size() == 3);
}

TEST_CASE("source, model, sweep and tag filters", "[db][query]") {
    Fixture f;
    Query s;
    s.source = MotionSource::kNetwork;
    CHECK(ids_of(run_query(f.lib, s)) == f.expected([](const MotionRecord& r) {
        return r.motion.source == MotionSource::kNetwork;
    }));
    Query m;
    m.model = "mlp";
    CHECK(ids_of(run_query(f.lib, m)) ==
          f.expected([&](const MotionRecord& r) { return r.model_id == f.model_id; }));
    Query w;
    w.sweep_id = f.sweep_id;
    CHECK(ids_of(run_query(f.lib, w)) ==
          f.expected([&](const MotionRecord& r) { return r.sweep_id == f.sweep_id; }));
    Query t;
    t.tags = {"left", "slow"};
    CHECK(ids_of(run_query(f.lib, t)) == f.expected([](const MotionRecord& r) {
        return has_tag(r, "left") && has_tag(r, "slow");
    }));
    Query h;
    h.hand = Hand::kLeft;
    const auto left =
        f.expected([](const MotionRecord& r) { return r.motion.hand == Hand::kLeft; });
    REQUIRE(left.size() == 100);
    CHECK(ids_of(run_query(f.lib, h)) == left);
    auto left_rows = run_query(f.lib, h);
    REQUIRE(left_rows.ok());
    CHECK(std::all_of(left_rows->begin(), left_rows->end(),
                      [](const auto& r) { return r.hand == Hand::kLeft; }));
    h.hand = Hand::kRight;
    h.source = MotionSource::kGroundTruth;
    CHECK(ids_of(run_query(f.lib, h)) == f.expected([](const MotionRecord& r) {
        return r.motion.hand == Hand::kRight && r.motion.source == MotionSource::kGroundTruth;
    }));
    // With a goal: nearest left-hand reaches.
    Query hk;
    hk.hand = Hand::kLeft;
    hk.goal_near = GoalNear{Vec3(0.3, 1.2, 0.4), std::nullopt, 5};
    auto hk_rows = run_query(f.lib, hk);
    REQUIRE(hk_rows.ok());
    REQUIRE(hk_rows->size() == 5);
    CHECK(std::all_of(hk_rows->begin(), hk_rows->end(),
                      [](const auto& r) { return r.hand == Hand::kLeft; }));
    Query none;
    none.tags = {"never-used"};
    CHECK(ids_of(run_query(f.lib, none)).empty());
    Query bad;
    bad.model = "no-such-model";
    CHECK_THAT(run_query(f.lib, bad).error().message, Catch::Contains("no model 'no-such-model'"));
}

TEST_CASE("order and limit", "[db][query]") {
    Fixture f;
    Query q;
    q.order_by = QueryField::kVelocity;
    q.descending = true;
    q.limit = 10;
    auto rows = run_query(f.lib, q);
    REQUIRE(rows.ok());
    REQUIRE(rows->size() == 10);
    std::vector<double> speeds;
    for (const auto& r : f.records) speeds.push_back(r.motion.params.velocity_mps);
    std::sort(speeds.rbegin(), speeds.rend());
    for (size_t i = 0; i < 10; ++i) CHECK((*rows)[i].velocity_mps == speeds[i]);

    // k nearest, then ordered by height.
    Query k;
    k.goal_near = GoalNear{Vec3(0, 1.2, 0.4), std::nullopt, 8};
    k.order_by = QueryField::kHeight;
    auto near = run_query(f.lib, k);
    REQUIRE(near.ok());
    REQUIRE(near->size() == 8);
    CHECK(std::is_sorted(near->begin(), near->end(),
                         [](const auto& a, const auto& b) { return a.height_m < b.height_m; }));
}

TEST_CASE("invalid queries are clear errors", "[db][query]") {
    CHECK_THAT(parse_query_field("colour").error().message,
               Catch::Contains("unknown query field 'colour': valid are id, height, velocity"));
    CHECK(*parse_query_field("goal-error") == QueryField::kHandPositionError);
    CHECK(*parse_query_field("uncorrected-goal-error") ==
          QueryField::kUncorrectedHandPositionError);
    CHECK(*parse_query_field("uncorrected-rotation-error") ==
          QueryField::kUncorrectedHandRotationError);
    CHECK(*parse_query_field("uncorrected-foot-slide") == QueryField::kUncorrectedFootSlide);
    Query q;
    q.ranges = {{QueryField::kHeight, 1.9, 1.7}};
    CHECK_THAT(q.validate().error().message, Catch::Contains("range of height is empty"));
    q.ranges = {{QueryField::kHeight, NAN, 1.7}};
    CHECK_THAT(q.validate().error().message, Catch::Contains("NaN"));
    q = {};
    q.goal_near = GoalNear{Vec3(0, 1, 0), std::nullopt, std::nullopt};
    CHECK_THAT(q.validate().error().message,
               Catch::Contains("exactly one of a radius or a count k"));
    q.goal_near = GoalNear{Vec3(0, NAN, 0), 0.1, std::nullopt};
    CHECK_FALSE(q.validate().ok());
    q.goal_near = GoalNear{Vec3(0, 1, 0), -1.0, std::nullopt};
    CHECK_FALSE(q.validate().ok());
    q = {};
    q.order_by = QueryField::kGoalDistance;
    CHECK_THAT(q.validate().error().message, Catch::Contains("needs a goal point"));
    q = {};
    q.goal_box = GoalBox{Vec3(1, 0, 0), Vec3(0, 1, 1)};
    CHECK_THAT(q.validate().error().message, Catch::Contains("goal box is empty along x"));
    q = {};
    q.limit = 0;
    CHECK_FALSE(q.validate().ok());
}
