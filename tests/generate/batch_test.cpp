#include "core/generate/batch.hpp"

#include <catch2/catch.hpp>

#include "core/forward_kinematics.hpp"
#include "core/mirror.hpp"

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

TEST_CASE("with both hands, each index's hand comes from (seed, i) and left motions are mirrors",
          "[generate][batch][hand]") {
    BatchOptions o;
    o.seed = 22;
    o.first_index = 40;
    o.count = 24;
    o.threads = 2;
    const auto right = generate_batch(o);
    o.sampling.hands = HandChoice::kBoth;
    const auto both = generate_batch(o);
    o.threads = 1;
    o.first_index = 52;  // a later slice alone: the same hands as within the whole
    o.count = 12;
    const auto tail = generate_batch(o);
    REQUIRE(right.ok());
    REQUIRE(both.ok());
    REQUIRE(tail.ok());
    int left = 0;
    for (std::size_t i = 0; i < both->size(); ++i) {
        const BatchItem& r = (*right)[i];
        const BatchItem& b = (*both)[i];
        CHECK(r.hand == Hand::kRight);
        CHECK(b.hand == sample_hand(o.seed, b.index, HandChoice::kBoth));
        if (i >= 12) CHECK((*tail)[i - 12].hand == b.hand);
        REQUIRE(r.outcome.accepted() == b.outcome.accepted());
        if (b.hand == Hand::kRight) {
            CHECK(b.params.goal_ws == r.params.goal_ws);
            if (b.outcome.accepted()) CHECK(b.outcome.motion().frames == r.outcome.motion().frames);
            continue;
        }
        ++left;
        CHECK(b.params.goal_ws == mirror_params(r.params).goal_ws);
        if (!b.outcome.accepted()) continue;
        const Motion& m = b.outcome.motion();
        CHECK(m.hand == Hand::kLeft);
        CHECK(m.params.goal_ws == b.params.goal_ws);
        CHECK(m.frames == mirror_motion(r.outcome.motion()).frames);
        const Skeleton s = *make_skeleton(m.params.height_m);
        const WorldPose w = forward_kinematics(s, *unpack_pose(m.frames.back()));
        CHECK((to_world(w, kLeftHand, s.end_site_ls[kLeftHand]) - m.params.goal_ws).norm() < 0.001);
    }
    // Half each, roughly: 24 fair coin flips land within 4..20 almost surely.
    CHECK(left >= 4);
    CHECK(left <= 20);
}

TEST_CASE("hand choices parse by name", "[generate][batch][hand]") {
    CHECK(parse_hand_choice("left") == HandChoice::kLeft);
    CHECK(parse_hand_choice("both") == HandChoice::kBoth);
    CHECK(parse_hand_choice("right") == HandChoice::kRight);
    CHECK_FALSE(parse_hand_choice("Left").has_value());
    CHECK(sample_hand(1, 5, HandChoice::kLeft) == Hand::kLeft);
}
