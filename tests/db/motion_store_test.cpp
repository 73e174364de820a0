#include "db/motion_store.hpp"

#include <catch2/catch.hpp>
#include <cstring>

#include "db/catalog.hpp"
#include "db/imported_clip.hpp"
#include "db/library_check.hpp"
#include "db/sha256.hpp"
#include "tests/db/synthetic_motion.hpp"
#include "tests/db/temp_dir.hpp"

using namespace reachdb;
using namespace reachdb::db;
using reachdb::testing::random_motion;
using reachdb::testing::TempDir;

namespace {

Library create(const TempDir& dir, const char* name = "library.db") {
    auto lib = Library::open(dir / name, {.access = Access::kCreate});
    REQUIRE(lib.ok());
    return std::move(*lib);
}

bool same_bits(const std::vector<PoseVector>& a, const std::vector<PoseVector>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(PoseVector)) == 0);
}

}  // namespace

TEST_CASE("motions read back with their metadata and bit-identical frames", "[db][store]") {
    TempDir dir;
    Library lib = create(dir);
    std::mt19937_64 rng(11);
    auto model = add_model(lib, {.name = "reach-mlp",
                                 .file_sha256 = sha256_hex(std::string_view("weights")),
                                 .training_config_json = R"({"epochs": 200})",
                                 .validation_metrics_json = R"({"val_loss": 0.01})"});
    REQUIRE(model.ok());
    auto sweep = add_sweep(
        lib, {.name = "grid-a", .description = "", .config_json = R"({"height": [1.6, 1.8]})"});
    REQUIRE(sweep.ok());

    std::vector<MotionRecord> records(3);
    records[0].motion = random_motion(rng, 60);
    records[0].seed = 1234;
    records[0].sweep_id = *sweep;
    records[0].tags = {"left", "reviewed"};
    records[1].motion = random_motion(rng, 0);
    records[1].motion.source = MotionSource::kNetwork;
    records[1].motion.hand = Hand::kLeft;
    records[1].motion.metrics.uncorrected_hand_position_error_m = 0.031;
    records[1].motion.metrics.uncorrected_hand_rotation_error_rad = 0.25;
    records[1].motion.metrics.uncorrected_foot_slide_m = 0.012;
    records[1].model_id = *model;
    records[2].motion = random_motion(rng, 5);
    records[2].motion.metrics = {};  // nothing measured

    auto ids = insert_motions(lib, records);
    REQUIRE(ids.ok());
    REQUIRE(ids->size() == 3);
    for (size_t i = 0; i < 3; ++i) {
        INFO("motion " << i);
        auto back = read_motion(lib, (*ids)[i]);
        REQUIRE(back.ok());
        const Motion& want = records[i].motion;
        const Motion& got = back->record.motion;
        CHECK(got.source == want.source);
        CHECK(got.hand == want.hand);
        CHECK(got.params.height_m == want.params.height_m);
        CHECK(got.params.velocity_mps == want.params.velocity_mps);
        CHECK(got.params.goal_ws == want.params.goal_ws);
        CHECK(got.params.goal_rot.coeffs() == want.params.goal_rot.coeffs());
        CHECK(got.duration_s == want.duration_s);
        CHECK(got.fps == want.fps);
        CHECK(same_bits(got.keyframes, want.keyframes));
        CHECK(same_bits(got.frames, want.frames));
        CHECK(back->record.seed == records[i].seed);
        CHECK(back->record.model_id == records[i].model_id);
        CHECK(back->record.sweep_id == records[i].sweep_id);
        CHECK(back->record.tags == records[i].tags);
        CHECK(back->created_at.size() == 24);
        const auto metric = [](const MotionMetrics& m) {
            return std::vector<double>{m.hand_position_error_m,
                                       m.hand_rotation_error_rad,
                                       m.min_clearance_m,
                                       m.max_foot_slide_m,
                                       m.limit_violation_rad,
                                       m.com_margin_m,
                                       m.jerk_mps3,
                                       m.path_straightness,
                                       m.uncorrected_hand_position_error_m,
                                       m.uncorrected_hand_rotation_error_rad,
                                       m.uncorrected_foot_slide_m};
        };
        const auto a = metric(got.metrics), b = metric(want.metrics);
        for (size_t k = 0; k < a.size(); ++k)
            CHECK((a[k] == b[k] || (std::isnan(a[k]) && std::isnan(b[k]))));
    }
    // One humanoid skeleton row per distinct height, with the 22 joints.
    auto sk = read_skeleton(lib, *read_motion(lib, (*ids)[0])->record.skeleton_id);
    REQUIRE(sk.ok());
    CHECK(sk->joint_names.size() == 22);
    CHECK(sk->height_m == records[0].motion.params.height_m);
    CHECK(sk->joint_names[kRightHand] == "RightHand");
}

TEST_CASE("a batch with a bad motion leaves the library as it was", "[db][store]") {
    TempDir dir;
    Library lib = create(dir);
    std::mt19937_64 rng(5);
    std::vector<MotionRecord> good(4);
    for (auto& r : good) r.motion = random_motion(rng, 2);
    REQUIRE(insert_motions(lib, good).ok());

    std::vector<MotionRecord> batch(3);
    for (auto& r : batch) r.motion = random_motion(rng, 2);
    SECTION("NaN body height") {
        batch[2].motion.params.height_m = NAN;
        auto r = insert_motions(lib, batch);
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message,
                   Catch::Contains("motion 2 of the batch: body height nan m is out of range"));
    }
    SECTION("NaN goal") {
        batch[1].motion.params.goal_ws.y() = NAN;
        auto r = insert_motions(lib, batch);
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("goal position"));
    }
    SECTION("non-unit goal rotation") {
        batch[0].motion.params.goal_rot = Quat(2, 0, 0, 0);
        CHECK_FALSE(insert_motions(lib, batch).ok());
    }
    SECTION("NaN in a frame") {
        batch[1].motion.frames[1][40] = NAN;
        auto r = insert_motions(lib, batch);
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("non-finite frame value"));
    }
    SECTION("infinite metric") {
        batch[1].motion.metrics.jerk_mps3 = INFINITY;
        CHECK_FALSE(insert_motions(lib, batch).ok());
    }
    SECTION("wrong keyframe count") {
        batch[1].motion.keyframes.pop_back();
        auto r = insert_motions(lib, batch);
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("10 keyframes: valid is 11"));
    }
    SECTION("network motion without a model") {
        batch[1].motion.source = MotionSource::kNetwork;
        CHECK_FALSE(insert_motions(lib, batch).ok());
    }
    SECTION("an unknown model id fails inside the transaction (foreign key)") {
        batch[2].motion.source = MotionSource::kNetwork;
        batch[2].model_id = 999;
        auto r = insert_motions(lib, batch);
        REQUIRE_FALSE(r.ok());
        CHECK_THAT(r.error().message, Catch::Contains("FOREIGN KEY"));
    }
    CHECK(*motion_count(lib) == 4);
    CHECK(*lib.connection().query_int("SELECT count(*) FROM motion_frames") == 4);
    CHECK(*lib.connection().query_int("SELECT count(*) FROM motion_goals") == 4);
    // And the library still takes a good batch afterwards (caches were reset).
    for (auto& r : batch) {
        r = MotionRecord();
        r.motion = random_motion(rng, 2);
    }
    auto again = insert_motions(lib, batch);
    INFO((again.ok() ? std::string() : again.error().message));
    REQUIRE(again.ok());
    CHECK(*motion_count(lib) == 7);
}

TEST_CASE("a bad batch is refused before the write lock, named by its generator index",
          "[db][store]") {
    TempDir dir;
    Library lib = create(dir);
    // Another writer holds the lock; a busy wait of 0 ms makes taking it fail at once.
    auto other = Library::open(dir / "library.db", {.access = Access::kReadWrite});
    REQUIRE(other.ok());
    REQUIRE(other->connection().exec("BEGIN IMMEDIATE").ok());
    auto waiting =
        Library::open(dir / "library.db", {.access = Access::kReadWrite, .busy_timeout_ms = 0});
    REQUIRE(waiting.ok());
    std::mt19937_64 rng(9);
    std::vector<MotionRecord> batch(3);
    for (auto& r : batch) r.motion = random_motion(rng, 2);
    batch[1].gen_index = 17;
    batch[1].motion.params.height_m = NAN;
    auto r = insert_motions(*waiting, batch);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message,
               Catch::Contains("motion of generator index 17: body height nan m is out of range"));
    // A good batch does need the lock.
    batch[1].motion.params.height_m = 1.7;
    CHECK_FALSE(insert_motions(*waiting, batch).ok());
    REQUIRE(other->connection().exec("ROLLBACK").ok());
    CHECK(insert_motions(*waiting, batch).ok());
}

TEST_CASE("a frame BLOB of the wrong size is a clear read error", "[db][store]") {
    TempDir dir;
    Library lib = create(dir);
    std::mt19937_64 rng(3);
    std::vector<MotionRecord> one(1);
    one[0].motion = random_motion(rng, 4);
    auto ids = insert_motions(lib, one);
    REQUIRE(ids.ok());
    REQUIRE(lib.connection()
                .exec("UPDATE motion_frames SET frames = substr(frames, 1, length(frames) - 4)")
                .ok());
    auto r = read_motion(lib, (*ids)[0]);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(
        r.error().message,
        Catch::Contains("motion 1 frames: frame BLOB of 1464 bytes does not match its header"));

    REQUIRE(lib.connection().exec("UPDATE motion_frames SET frames = X'00'").ok());
    CHECK_FALSE(read_motion(lib, (*ids)[0]).ok());
    CHECK_THAT(read_motion(lib, 99).error().message, Catch::Contains("no motion with id 99"));
}

TEST_CASE("models and sweeps are get-or-create and validated", "[db][store][catalog]") {
    TempDir dir;
    Library lib = create(dir);
    const ModelRecord m{.name = "mlp", .file_sha256 = sha256_hex(std::string_view("w1"))};
    auto a = add_model(lib, m);
    auto b = add_model(lib, m);
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    CHECK(*a == *b);
    CHECK_THAT(add_model(lib, {.name = "mlp", .file_sha256 = "abc"}).error().message,
               Catch::Contains("is not 64 lowercase hex digits"));
    CHECK_THAT(
        add_model(lib,
                  {.name = "mlp", .file_sha256 = m.file_sha256, .training_config_json = "epochs"})
            .error()
            .message,
        Catch::Contains("not a JSON object"));
    auto s = add_sweep(lib, {.name = "s", .description = "", .config_json = "{\"a\": 1}"});
    REQUIRE(s.ok());
    CHECK(*add_sweep(lib, {.name = "s", .description = "", .config_json = "{\"a\": 1}"}) == *s);
    CHECK_THAT(add_sweep(lib, {.name = "s", .description = "", .config_json = "{\"a\": 2}"})
                   .error()
                   .message,
               Catch::Contains("already exists in") &&
                   Catch::Contains("with another configuration") &&
                   Catch::Contains("(a: 1 there, 2 here)") &&
                   Catch::Contains("another sweep name (--name)"));
    CHECK_THAT(
        add_sweep(lib, {.name = "s", .description = "", .config_json = "{\"a\": 1, \"b\": 3}"})
            .error()
            .message,
        Catch::Contains("(b: none there, 3 here)"));
    CHECK(*find_model(lib, "mlp") == *a);
    CHECK(*find_model(lib, std::to_string(*a)) == *a);
    CHECK_FALSE(find_sweep(lib, "nope")->has_value());
}

TEST_CASE("imported clips keep their hierarchy, channels and exact bytes", "[db][store][import]") {
    TempDir dir;
    Library lib = create(dir);
    ImportedClip clip;
    clip.skeleton.kind = "bvh";
    clip.skeleton.joint_names = {"Pelvis", "Chest", "L_Thigh"};
    clip.skeleton.joint_parents = {-1, 0, 0};
    clip.skeleton.offsets_m = {Vec3(0, 0.95, 0), Vec3(0, 0.3, 0), Vec3(0.09, -0.04, 0)};
    clip.channel_count = 12;
    clip.channel_values.assign(2 * 12, 0.25f);
    clip.fps = 120;
    clip.duration_s = 1.0 / 120;
    clip.tags = {"mocap"};
    clip.file = {"walk.bvh", "bvh", std::string("HIERARCHY\r\n\0binary-safe", 24)};
    auto ids = import_clips(lib, std::span(&clip, 1));
    REQUIRE(ids.ok());
    auto file = read_imported_file(lib, (*ids)[0]);
    REQUIRE(file.ok());
    CHECK(file->bytes == clip.file.bytes);
    CHECK(file->file_name == "walk.bvh");
    CHECK(**find_imported(lib, clip.file.bytes) == (*ids)[0]);
    auto m = read_motion(lib, (*ids)[0]);
    REQUIRE(m.ok());
    CHECK(m->record.motion.source == MotionSource::kImported);
    CHECK(m->record.frame_dims == 12);
    CHECK(m->record.raw_frames == clip.channel_values);
    CHECK(m->record.motion.fps == 120);
    CHECK(m->record.tags == std::vector<std::string>{"mocap"});
    auto sk = read_skeleton(lib, *m->record.skeleton_id);
    REQUIRE(sk.ok());
    CHECK(sk->joint_names == clip.skeleton.joint_names);
    CHECK(sk->joint_parents == clip.skeleton.joint_parents);
    CHECK_FALSE(sk->height_m.has_value());
    CHECK_THAT(read_imported_file(lib, 999).error().message,
               Catch::Contains("not an imported clip"));

    // A clip with a bad hierarchy imports nothing, not even the good clip before it.
    ImportedClip bad = clip;
    bad.skeleton.joint_parents = {-1, 5, 0};
    const ImportedClip both[] = {clip, bad};
    auto r = import_clips(lib, both);
    REQUIRE_FALSE(r.ok());
    CHECK_THAT(r.error().message,
               Catch::Contains("walk.bvh: skeleton joint 1 'Chest' has parent 5"));
    CHECK(*motion_count(lib) == 1);

    // check_library sees the clip as sound, and a changed byte as a problem.
    CHECK(check_library(lib)->ok());
    REQUIRE(
        lib.connection().exec("UPDATE imported_files SET bytes = X'00' || substr(bytes, 2)").ok());
    auto report = check_library(lib);
    REQUIRE(report.ok());
    REQUIRE(report->problems.size() == 1);
    CHECK_THAT(report->problems[0],
               Catch::Contains("imported file 'walk.bvh' does not match its SHA-256"));
}
