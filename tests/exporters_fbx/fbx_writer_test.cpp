#include "exporters/fbx_writer.hpp"

#include <catch2/catch.hpp>
#include <filesystem>

#include "core/forward_kinematics.hpp"
#include "core/postures.hpp"
#include "tests/exporters_fbx/assimp_sampling.hpp"
#include "tests/exporters_fbx/scratch_file.hpp"
#include "tests/exporters_fbx/test_clip.hpp"

using namespace reachdb;

namespace {
// The interop tolerance of the issue; the measured worst is below 1e-6 m (docs/fbx-gltf.md).
constexpr double kInteropToleranceM = 1e-3;
constexpr std::uint32_t kSeed = 7;

// Compare Assimp's world positions of every joint with reachdb's FK.
void check_against_fk(const std::filesystem::path& path, const Skeleton& skeleton,
                      const std::vector<Pose>& frames, double fps, double metres_per_unit) {
    const Result<test::AssimpClip> clip =
        test::read_with_assimp(path, static_cast<int>(frames.size()), fps);
    REQUIRE(clip.ok());
    CHECK(clip->animation_count == 1);
    CHECK(clip->duration_s == Approx((frames.size() - 1) / fps).epsilon(1e-6));
    double worst = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const WorldPose world = forward_kinematics(skeleton, frames[f]);
        for (int j = 0; j < kJointCount; ++j) {
            const auto it = clip->frames[f].find(std::string(kJointNames[j]));
            REQUIRE(it != clip->frames[f].end());
            worst = std::max(worst, (it->second * metres_per_unit - world.position_ws[j]).norm());
        }
    }
    INFO(path.filename() << ": worst joint error " << worst << " m");
    CHECK(worst < kInteropToleranceM);
}
}  // namespace

TEST_CASE("frame times are FBX ticks, exact at standard rates", "[exporters][fbx]") {
    CHECK(fbx_frame_time(1, 30) == 1539538600);
    CHECK(fbx_frame_time(30, 30) == kFbxTicksPerSecond);
    CHECK(fbx_frame_time(24, 24) == kFbxTicksPerSecond);
    CHECK(fbx_frame_time(3, 45) == kFbxTicksPerSecond / 15);
}

TEST_CASE("the same clip gives the same bytes", "[exporters][fbx]") {
    const Skeleton s = *make_skeleton(1.75);
    const auto frames = test::make_test_clip(s, 10, kSeed);
    CHECK(*encode_fbx(s, frames, 30) == *encode_fbx(s, frames, 30));
}

TEST_CASE("Assimp reads the FBX with reachdb's joint positions", "[exporters][fbx][interop]") {
    const Skeleton s = *make_skeleton(1.66);
    const auto frames = test::make_test_clip(s, 31, kSeed);

    SECTION("centimetres at 30 fps") {
        const test::ScratchFile scratch("assimp_cm.fbx");
        const auto& path = scratch.path();
        REQUIRE(write_fbx(path, s, frames, 30).ok());
        check_against_fk(path, s, frames, 30, 0.01);
    }
    SECTION("metres at a custom 45 fps") {
        FbxOptions options;
        options.units = FbxUnits::kMetres;
        const test::ScratchFile scratch("assimp_m.fbx");
        const auto& path = scratch.path();
        REQUIRE(write_fbx(path, s, frames, 45, options).ok());
        check_against_fk(path, s, frames, 45, 1.0);
        CHECK(test::read_with_assimp(path, 1, 45)->unit_scale_factor == Approx(100));
    }
    SECTION("with the root joint and the body mesh") {
        FbxOptions options;
        options.with_root_joint = true;
        options.with_mesh = true;
        const test::ScratchFile scratch("assimp_root_mesh.fbx");
        const auto& path = scratch.path();
        REQUIRE(write_fbx(path, s, frames, 60, options).ok());
        check_against_fk(path, s, frames, 60, 0.01);
        const auto clip = test::read_with_assimp(path, static_cast<int>(frames.size()), 60);
        CHECK(clip->mesh_count == 1);
        // A cluster per rig joint, the weightless root included (its bind pose is needed too).
        CHECK(clip->bone_count == kJointCount + 1);
        CHECK(clip->channel_count == kJointCount + 1);
        for (std::size_t f = 0; f < frames.size(); ++f) {
            const Vec3 root = clip->frames[f].at("root") * 0.01;
            CHECK((root - Vec3(frames[f].root_ws.x(), 0, frames[f].root_ws.z())).norm() <
                  kInteropToleranceM);
        }
    }
}

TEST_CASE("bad clips and options are refused with the reason", "[exporters][fbx]") {
    const Skeleton s = *make_skeleton(1.75);
    const std::vector<Pose> one{rest_pose(s)};
    auto message = [&](std::span<const Pose> frames, double fps, const FbxOptions& options = {}) {
        const auto r = encode_fbx(s, frames, fps, options);
        REQUIRE_FALSE(r.ok());
        return r.error().message;
    };
    CHECK_THAT(message(one, 0), Catch::Contains("frame rate 0"));
    CHECK_THAT(message(one, -24), Catch::Contains("frame rate -24"));
    CHECK_THAT(message(one, NAN), Catch::Contains("frame rate nan"));
    CHECK_THAT(message(one, 5000), Catch::Contains("at most 1000"));
    CHECK_THAT(message({}, 30), Catch::Contains("0 frames"));

    std::vector<Pose> bad(3, rest_pose(s));
    bad[2].local[kLeftForeArm] = Quat(0.5, 0, 0, 0);
    CHECK_THAT(message(bad, 30),
               Catch::Contains("frame 2, joint LeftForeArm") && Catch::Contains("unit quaternion"));
    bad[2] = rest_pose(s);
    bad[1].root_ws.y() = INFINITY;
    CHECK_THAT(message(bad, 30), Catch::Contains("frame 1: root position"));

    FbxOptions options;
    options.clip_name = "";
    CHECK_THAT(message(one, 30, options), Catch::Contains("clip name"));
    options.clip_name = "a\nb";
    CHECK_THAT(message(one, 30, options), Catch::Contains("control character"));

    const Status missing = write_fbx("/nonexistent-folder/x.fbx", s, one, 30);
    REQUIRE_FALSE(missing.ok());
    CHECK_THAT(missing.error().message, Catch::Contains("does not exist"));
}
