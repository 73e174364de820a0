#include "exporters/bvh.hpp"

#include <catch2/catch.hpp>
#include <random>

#include "core/forward_kinematics.hpp"
#include "core/postures.hpp"
#include "tests/support/random_pose.hpp"

using namespace reachdb;

namespace {
// The round-trip bound: same joint world positions within 0.1 mm.
constexpr double kRoundTripM = 1e-4;
// Values are written with 6 decimals: 1e-8 m in cm files, 1e-6 m in m files,
// 1e-6 degrees; a stricter bound than the shows nothing is lost.
constexpr double kWrittenPrecisionM = 1e-5;

std::vector<Pose> random_poses(const Skeleton& s, int count, unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<Pose> poses;
    for (int i = 0; i < count; ++i) poses.push_back(testing::random_pose_within_limits(s, rng));
    return poses;
}

double worst_joint_error_m(const Skeleton& s, const std::vector<Pose>& poses, const BvhClip& clip) {
    double worst = 0;
    for (int f = 0; f < static_cast<int>(poses.size()); ++f) {
        const WorldPose w = forward_kinematics(s, poses[f]);
        const std::vector<Vec3> got = bvh_world_positions(clip, f);
        for (int j = 0; j < kJointCount; ++j)
            worst = std::max(worst, (got[j] - w.position_ws[j]).norm());
        // The RightHand End Site is the palm centre, the reach point.
        const Quat hand = bvh_world_rotations(clip, f)[kRightHand];
        const Vec3 palm =
            got[kRightHand] + hand * (*clip.joints[kRightHand].end_site * clip.metres_per_unit);
        worst = std::max(worst, (palm - palm_position_ws(s, w)).norm());
    }
    return worst;
}

std::string error_of(std::string_view text) {
    auto r = parse_bvh(text);
    return r ? std::string("(parsed)") : r.error().message;
}

constexpr std::string_view kSmallBvh =
    "HIERARCHY\n"
    "ROOT root\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
    "Yrotation\n"
    "\tJOINT child\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 5 0\n\t\t}\n\t}\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.04\n"
    "1 2 3 0 0 0 0 0 0\n"
    "1 2 3 90 0 0 0 0 0\n";
}  // namespace

TEST_CASE("bvh round trip keeps every joint world position in cm and m", "[exporters][bvh]") {
    const auto root_offset = GENERATE(BvhRootOffset::kZero, BvhRootOffset::kRest);
    for (BvhUnits units : {BvhUnits::kCentimetres, BvhUnits::kMetres}) {
        for (double height_m : {1.50, 1.80, 2.05}) {
            const Skeleton s = *make_skeleton(height_m);
            const std::vector<Pose> poses = random_poses(s, 12, 7);
            const BvhClip written = humanoid_clip(s, poses, 30.0, units, root_offset);
            // The clip itself matches FK before any text is involved.
            CHECK(worst_joint_error_m(s, poses, written) < 1e-9);
            auto read = parse_bvh(format_bvh(written), metres_per_unit(units));
            REQUIRE(read.ok());
            REQUIRE(read->frames.size() == poses.size());
            const double worst = worst_joint_error_m(s, poses, *read);
            CHECK(worst < kRoundTripM);
            CHECK(worst < kWrittenPrecisionM);
            WARN("round trip " << (units == BvhUnits::kMetres ? "m" : "cm") << " root offset "
                               << root_offset_name(root_offset) << " height " << height_m
                               << ": worst error " << worst * 1000 << " mm");
        }
    }
}

TEST_CASE("bvh round trip through humanoid_poses gives back the poses", "[exporters][bvh]") {
    const Skeleton s = *make_skeleton(1.75);
    const std::vector<Pose> poses = random_poses(s, 8, 21);
    auto read = parse_bvh(format_bvh(humanoid_clip(s, poses, 60.0, BvhUnits::kMetres)), 1.0);
    REQUIRE(read.ok());
    auto back = humanoid_poses(*read);
    REQUIRE(back.ok());
    REQUIRE(back->size() == poses.size());
    for (size_t f = 0; f < poses.size(); ++f) {
        const WorldPose a = forward_kinematics(s, poses[f]);
        const WorldPose b = forward_kinematics(s, (*back)[f]);
        for (int j = 0; j < kJointCount; ++j)
            CHECK((a.position_ws[j] - b.position_ws[j]).norm() < kRoundTripM);
    }
}

TEST_CASE("bvh angles crossing 180 degrees are unwrapped without jumps", "[exporters][bvh]") {
    const Skeleton s = *make_skeleton(1.80);
    // The body turns one and a half times about Y while the right arm swings
    // and the spine twists: every joint crosses the +-180 seam at some frame.
    constexpr int kFrames = 90;
    constexpr double kTurnRad = 3 * kPi;
    std::vector<Pose> poses;
    for (int f = 0; f < kFrames; ++f) {
        Pose p = standing_pose(s);
        const double t = double(f) / (kFrames - 1);
        p.local[kHips] = axis_rotation(1, kTurnRad * t) * axis_rotation(0, 0.3);
        p.local[kRightArm] = axis_rotation(1, 2 * kPi * t) * axis_rotation(2, 0.4);
        p.local[kSpine] = axis_rotation(2, 2.5 * kPi * t);
        poses.push_back(p);
    }
    const BvhClip written = humanoid_clip(s, poses, 30.0);
    auto read = parse_bvh(format_bvh(written));
    REQUIRE(read.ok());
    CHECK(worst_joint_error_m(s, poses, *read) < kRoundTripM);
    // Per frame no joint turns more than 2.5 * pi / 89 rad (~5.1 deg); an
    // unwrapped channel changes by at most a few times that, a wrapped one by ~360.
    constexpr double kMaxStepDeg = 30.0;
    double largest_step = 0;
    for (size_t f = 1; f < read->frames.size(); ++f)
        for (size_t c = 3; c < read->frames[f].size(); ++c)
            largest_step =
                std::max(largest_step, std::abs(read->frames[f][c] - read->frames[f - 1][c]));
    CHECK(largest_step < kMaxStepDeg);
    // The Hips yaw channel (Yrotation, the root's 6th) really runs past 180.
    CHECK(std::abs(read->frames.back()[5]) > 360.0);
}

TEST_CASE("bvh writer follows the documented conventions", "[exporters][bvh]") {
    const Skeleton s = *make_skeleton(1.80);
    const Pose rest = rest_pose(s);
    const std::string text = format_bvh(humanoid_clip(s, std::span(&rest, 1), 30.0));
    // Root OFFSET 0 0 0 by default: readers that add OFFSET and position
    // channels (three.js) and readers that replace it (Blender) agree.
    CHECK(text.find("ROOT Hips\n{\n\tOFFSET 0.000000 0.000000 0.000000\n"
                    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n") !=
          std::string::npos);
    CHECK(text.find("\n0.000000 98.100000 0.000000 ") != std::string::npos);  // absolute channels
    const std::string rest_form = format_bvh(
        humanoid_clip(s, std::span(&rest, 1), 30.0, BvhUnits::kCentimetres, BvhRootOffset::kRest));
    CHECK(rest_form.find("ROOT Hips\n{\n\tOFFSET 0.000000 98.100000 0.000000\n") !=
          std::string::npos);
    CHECK(rest_form.find("\n0.000000 98.100000 0.000000 ") != std::string::npos);
    // Either form gives back the rest Hips: the OFFSET, or the legs standing on the floor.
    for (const std::string* t : {&text, &rest_form})
        CHECK((humanoid_rest_hips_m(*parse_bvh(*t)) - s.offset_ls[kHips]).norm() < 1e-8);
    CHECK(text.find("Frame Time: 0.03333333333\n") != std::string::npos);
    auto clip = parse_bvh(text);
    REQUIRE(clip.ok());
    REQUIRE(clip->joints.size() == static_cast<size_t>(kJointCount));
    for (int j = 0; j < kJointCount; ++j) {
        CHECK(clip->joints[j].name == kJointNames[j]);
        CHECK(clip->joints[j].channels.size() == (j == kHips ? 6u : 3u));
        CHECK(clip->joints[j].end_site.has_value() == is_leaf(j));
    }
    const Vec3 palm_cm = *clip->joints[kRightHand].end_site;
    CHECK((palm_cm * 0.01 - s.end_site_ls[kRightHand]).norm() < 1e-8);
    // Frame time keeps 10 significant digits.
    CHECK(std::abs(clip->frame_time_s - 1.0 / 30.0) < 1e-11);
}

TEST_CASE("bvh reader takes any valid hierarchy and layout", "[exporters][bvh]") {
    SECTION("tabs, CRLF, scientific notation, any channel order, named End Site") {
        const std::string text =
            "HIERARCHY\r\nROOT\tPelvis Bone\r\n{\r\n OFFSET 1e1 0 -0.5E+0\r\n"
            " CHANNELS 3 Xrotation Yrotation Zrotation\r\n"
            " JOINT arm\r\n {\r\n  OFFSET 0 +2 0\r\n  CHANNELS 6 Xrotation Zposition Yrotation "
            "Xposition Zrotation Yposition\r\n"
            "  End Site tip\r\n  {\r\n   OFFSET 0 1 0\r\n  }\r\n }\r\n}\r\n"
            "MOTION\r\nFrames:\t1\r\nFrame Time:\t8.3333333e-03\r\n"
            "90 0 0\t0 5 0 1 0 2\r\n";
        auto clip = parse_bvh(text, 1.0);
        REQUIRE(clip.ok());
        REQUIRE(clip->joints.size() == 2);
        CHECK(clip->joints[0].name == "Pelvis_Bone");
        CHECK(clip->joints[0].offset.isApprox(Vec3(10, 0, -0.5)));
        CHECK(clip->joints[1].parent == 0);
        CHECK(clip->joints[1].channels.size() == 6);
        CHECK(clip->joints[1].end_site->isApprox(Vec3(0, 1, 0)));
        CHECK(clip->frame_time_s == Approx(1.0 / 120).epsilon(1e-6));
        // Root: no position channels, so its OFFSET; rotated 90 about X.
        // arm: position channels (x 1, y 2, z 5) replace its OFFSET.
        const auto p = bvh_world_positions(*clip, 0);
        CHECK((p[0] - Vec3(10, 0, -0.5)).norm() < 1e-12);
        CHECK((p[1] - (Vec3(10, 0, -0.5) + Vec3(1, -5, 2))).norm() < 1e-12);
    }
    SECTION("several roots, lone CR line ends, no frames") {
        const std::string text =
            "HIERARCHY\rROOT a\r{\rOFFSET 0 0 0\rCHANNELS 0\r}\rROOT b\r{\rOFFSET 1 2 3\r"
            "CHANNELS 3 Zposition Yposition Xposition\r}\rMOTION\rFrames: 0\rFrame Time: 0.01\r";
        auto clip = parse_bvh(text);
        REQUIRE(clip.ok());
        CHECK(clip->joints.size() == 2);
        CHECK(clip->joints[1].parent == -1);
        CHECK(clip->frames.empty());
        // Frame -1 is the rest pose from the OFFSETs.
        CHECK((bvh_world_positions(*clip, -1)[1] - Vec3(0.01, 0.02, 0.03)).norm() < 1e-12);
    }
    SECTION("CMU style: leading-dot numbers, keywords in capitals, a BOM") {
        const std::string text =
            "\xEF\xBB\xBFHIERARCHY\nROOT Hips\n{\n\tOFFSET 0.00000 0.00000 0.00000\n"
            "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
            "\tEND SITE\n\t{\n\t\tOFFSET -.5 .25 0\n\t}\n}\nMOTION\nFRAMES: 1\nFRAME TIME: "
            ".0083333\n"
            "9.3722 17.8693 -17.3198 -.8 -.1 -1.\n";
        auto clip = parse_bvh(text);
        REQUIRE(clip.ok());
        CHECK(clip->frame_time_s == Approx(0.0083333));
        CHECK(clip->joints[0].end_site->isApprox(Vec3(-0.5, 0.25, 0)));
        CHECK((bvh_world_positions(*clip, 0)[0] - Vec3(0.093722, 0.178693, -0.173198)).norm() <
              1e-12);
    }
    SECTION("format then parse reproduces a foreign clip") {
        auto clip = parse_bvh(kSmallBvh);
        REQUIRE(clip.ok());
        auto again = parse_bvh(format_bvh(*clip));
        REQUIRE(again.ok());
        CHECK(format_bvh(*again) == format_bvh(*clip));
        const auto p = bvh_world_positions(*again, 1);
        // Zrotation 90 turns the child's +Y offset to -X.
        CHECK((p[1] - Vec3(0.01 - 0.10, 0.02, 0.03)).norm() < 1e-12);
    }
}

TEST_CASE("bvh reader reports malformed input with its line", "[exporters][bvh]") {
    const std::string head =
        "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\n";
    const std::string motion = "MOTION\nFrames: 2\nFrame Time: 0.1\n";
    struct Case {
        std::string text;
        std::string expected;
    };
    const Case cases[] = {
        {"", "line 1: expected HIERARCHY"},
        {"HIERARCHY\n", "line 2: file ends before MOTION"},
        {"HIERARCHY\nROOT\n{\n", "line 2: expected a joint name after ROOT"},
        {"HIERARCHY\nROOT r\nOFFSET 0 0 0\n", "line 3: expected '{' after ROOT r"},
        {"HIERARCHY\nROOT r\n{\nOFFSET 0 x 0\n", "line 4: expected an OFFSET coordinate"},
        {"HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 7", "line 5: channel count '7'"},
        {"HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 2 Xrotation Wrotation\n",
         "line 5: unknown channel 'Wrotation'"},
        {"HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 2 Xrotation Xrotation\n",
         "line 5: channel Xrotation appears twice"},
        {"HIERARCHY\nROOT r\n{\nCHANNELS 0\n}\n", "line 5: joint r has no OFFSET"},
        {"HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n", "file ends inside joint r"},
        {"HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nMOTION\n", "line 5: MOTION inside joint r"},
        {"HIERARCHY\n}\n", "line 2: '}' without an open joint"},
        {"HIERARCHY\nJOINT j\n{\n", "line 2: JOINT outside any ROOT"},
        {"HIERARCHY\nMOTION\n", "line 2: the hierarchy has no ROOT"},
        {"HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nEnd Site\n{\nCHANNELS 0\n",
         "line 7: CHANNELS inside an End Site"},
        {"HIERARCHY\nROOT r\n{\nbanana\n", "line 4: unexpected 'banana'"},
        {head + "MOTION\nFrames: -3\n", "line 8: frame count '-3'"},
        {head + "MOTION\nFrames: 99999999999999999999\n", "line 8: frame count"},
        {head + "MOTION\nFrames: 1\nFrame Time: 0\n", "line 9: frame time '0'"},
        {head + "MOTION\nFrames: 1\nFrame Time: nan\n", "line 9: frame time 'nan'"},
        {head + "MOTION\nFrames: 1\nFrametime: 0.1\n", "line 9: expected 'Frame Time:'"},
        {head + motion + "1 2 3\n", "line 11: file ends after 1 of the 2 frames"},
        {head + motion + "1 2 3\n1 2\n", "line 11: frame 1 has 2 values, expected 3"},
        {head + motion + "1 2 3\n1 2 3 4\n", "line 11: frame 1 has more than the 3 values"},
        {head + motion + "1 2 3\n1 inf 3\n",
         "line 11: frame 1: expected a finite number, found 'inf'"},
        {head + motion + "1 2 3\n1 2 3\n4\n", "line 12: data after the 2 frames"},
    };
    for (const Case& c : cases) {
        INFO(c.text);
        CHECK_THAT(error_of(c.text), Catch::Contains(c.expected));
        auto clip = parse_bvh(c.text);
        REQUIRE_FALSE(clip.ok());
        CHECK(clip.error().kind == ErrorKind::kCorrupt);
    }
}

TEST_CASE("bvh reader bounds what a header may ask for", "[exporters][bvh]") {
    // 1e6 frames of 6 channels is allowed by the header but the data is absent:
    // an error, not a 48 MB allocation per missing frame.
    const std::string text =
        "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Xrotation "
        "Yrotation Zrotation\n}\n"
        "MOTION\nFrames: 1000000\nFrame Time: 0.1\n0 0 0 0 0 0\n";
    CHECK_THAT(error_of(text), Catch::Contains("file ends after 1 of the 1000000 frames"));
    // Deep nesting is parsed without recursion.
    std::string deep = "HIERARCHY\n";
    for (int i = 0; i < 5000; ++i)
        deep += (i ? "JOINT j\n{\nOFFSET 0 1 0\n" : "ROOT r\n{\nOFFSET 0 0 0\n");
    deep += std::string(5000, '}') + "\nMOTION\nFrames: 0\nFrame Time: 1\n";
    CHECK_THAT(error_of(deep), Catch::Contains("'}}}"));  // one token: braces must be apart
    std::string deep_ok = "HIERARCHY\n";
    for (int i = 0; i < 5000; ++i)
        deep_ok += (i ? "JOINT j\n{\nOFFSET 0 1 0\n" : "ROOT r\n{\nOFFSET 0 0 0\n");
    for (int i = 0; i < 5000; ++i) deep_ok += "}\n";
    deep_ok += "MOTION\nFrames: 0\nFrame Time: 1\n";
    auto clip = parse_bvh(deep_ok);
    REQUIRE(clip.ok());
    CHECK(bvh_world_positions(*clip, -1).back().y() == Approx(49.99));
}

TEST_CASE("the root offset option is named zero or rest", "[exporters][bvh]") {
    CHECK(*parse_root_offset("zero") == BvhRootOffset::kZero);
    CHECK(*parse_root_offset("rest") == BvhRootOffset::kRest);
    const auto bad = parse_root_offset("hips");
    REQUIRE_FALSE(bad.ok());
    CHECK(bad.error().message == "unknown BVH root offset 'hips': valid are zero, rest");
}

TEST_CASE("humanoid_poses rejects a hierarchy that is not ours", "[exporters][bvh]") {
    auto foreign = parse_bvh(kSmallBvh);
    REQUIRE(foreign.ok());
    CHECK_THAT(humanoid_poses(*foreign).error().message, Catch::Contains("2 joints"));
    CHECK(humanoid_poses(*foreign).error().kind == ErrorKind::kUnsupported);
    const Skeleton s = *make_skeleton(1.80);
    const Pose rest = rest_pose(s);
    BvhClip clip = humanoid_clip(s, std::span(&rest, 1), 30.0);
    clip.joints[kHead].name = "Skull";
    CHECK_THAT(humanoid_poses(clip).error().message, Catch::Contains("'Skull'"));
    clip = humanoid_clip(s, std::span(&rest, 1), 30.0);
    clip.joints[kLeftArm].parent = kSpine2;
    CHECK_THAT(humanoid_poses(clip).error().message, Catch::Contains("LeftArm has parent Spine2"));
}
