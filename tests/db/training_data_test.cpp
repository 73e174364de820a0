#include "db/training_data.hpp"

#include <catch2/catch.hpp>
#include <cstring>
#include <nlohmann/json.hpp>

#include "db/catalog.hpp"
#include "db/model_metrics.hpp"
#include "db/motion_store.hpp"
#include "db/sha256.hpp"
#include "tests/db/synthetic_motion.hpp"
#include "tests/db/temp_dir.hpp"

using namespace reachdb;
using namespace reachdb::db;
using reachdb::testing::random_motion;
using reachdb::testing::TempDir;

TEST_CASE("training data: ground-truth keyframes, params and the library's split",
          "[db][training]") {
    TempDir dir;
    auto lib = Library::open(dir / "library.db", {.access = Access::kCreate});
    REQUIRE(lib.ok());
    std::mt19937_64 rng(5);
    auto model = add_model(*lib, {.name = "m", .file_sha256 = sha256_hex(std::string_view("w"))});
    REQUIRE(model.ok());
    std::vector<MotionRecord> records(5);
    for (std::size_t i = 0; i < records.size(); ++i) {
        records[i].motion = random_motion(rng, 8);
        records[i].validation = i == 1 || i == 4;
    }
    records[2].motion.source = MotionSource::kNetwork;  // not training data
    records[2].model_id = *model;
    records[2].validation.reset();
    records[3].motion.params.height_m = 1.99;
    auto ids = insert_motions(*lib, records);
    REQUIRE(ids.ok());

    auto data = load_training_data(*lib);
    REQUIRE(data.ok());
    REQUIRE(data->ids == std::vector<int64_t>{(*ids)[0], (*ids)[1], (*ids)[3], (*ids)[4]});
    CHECK(data->validation == std::vector<int8_t>{0, 1, 0, 1});
    const Motion& back = data->motions[2];
    const Motion& sent = records[3].motion;
    REQUIRE(back.keyframes.size() == sent.keyframes.size());
    CHECK(std::memcmp(back.keyframes.data(), sent.keyframes.data(),
                      sent.keyframes.size() * sizeof(PoseVector)) == 0);
    CHECK(back.frames.empty());  // dense frames are not read
    CHECK(back.params.height_m == sent.params.height_m);
    CHECK(back.params.goal_ws == sent.params.goal_ws);
    CHECK(back.metrics.min_clearance_m == sent.metrics.min_clearance_m);
    const auto split = library_split(*data);
    REQUIRE(split.ok());
    CHECK(split->validation == std::vector<long>{1, 3});
    CHECK(split->training == std::vector<long>{0, 2});

    Query tall;
    tall.ranges.push_back({QueryField::kHeight, 1.98, 2.0});
    auto filtered = load_training_data(*lib, tall);
    REQUIRE(filtered.ok());
    CHECK(filtered->ids == std::vector<int64_t>{(*ids)[3]});
    CHECK(library_split(*filtered).error().message ==
          "the library's split: split of 1 motions with 0 held out: valid is at least one motion "
          "for training and one for validation");
    Query network;
    network.source = MotionSource::kNetwork;
    CHECK(load_training_data(*lib, network).error().message ==
          "training data are ground-truth motions: source 'network' is not valid here");

    SECTION("a motion without a flag has no known split") {
        REQUIRE(lib->connection()
                    .exec("UPDATE motions SET is_validation = NULL WHERE id = " +
                          std::to_string((*ids)[3]))
                    .ok());
        auto again = load_training_data(*lib);
        REQUIRE(again.ok());
        CHECK(library_split(*again).error().message.find(
                  "has no validation flag (is_validation is NULL)") != std::string::npos);
    }
    SECTION("left-hand reaches are left out") {
        REQUIRE(
            lib->connection()
                .exec("UPDATE motions SET hand = 'left' WHERE id = " + std::to_string((*ids)[0]))
                .ok());
        auto right = load_training_data(*lib);
        REQUIRE(right.ok());
        CHECK(right->ids == std::vector<int64_t>{(*ids)[1], (*ids)[3], (*ids)[4]});
    }
    SECTION("a model's validation metrics are found by checksum and replaced") {
        auto found = find_model_by_sha256(*lib, sha256_hex(std::string_view("w")));
        REQUIRE(found.ok());
        CHECK(*found == *model);
        CHECK(!find_model_by_sha256(*lib, "00")->has_value());
        REQUIRE(set_model_validation_metrics(*lib, *model, R"({"eval": {"mse": 0.5}})").ok());
        CHECK(nlohmann::json::parse(*model_validation_metrics(*lib, *model))["eval"]["mse"] == 0.5);
        CHECK(!set_model_validation_metrics(*lib, *model, "[1]").ok());
        CHECK(!set_model_validation_metrics(*lib, *model + 7, "{}").ok());
        CHECK(!model_validation_metrics(*lib, *model + 7).ok());
    }
}
