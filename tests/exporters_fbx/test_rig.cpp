#include "tests/exporters_fbx/test_rig.hpp"

#include <cmath>
#include <random>

namespace reachdb::test {

namespace {
Quat turn(const Vec3& axis, double angle_rad) {
    return Quat(Eigen::AngleAxisd(angle_rad, axis.normalized()));
}

// A box around the segment from a to b (rig world frame, metres), its
// vertices weighted between the two joints by how far along they are.
void add_box(SkinnedMesh& mesh, const Vec3& a, const Vec3& b, int joint_a, int joint_b) {
    const Vec3 axis = (b - a).normalized();
    const Vec3 u = axis.unitOrthogonal() * 0.03;
    const Vec3 v = axis.cross(u);
    const int base = mesh.vertex_count();
    for (int end = 0; end < 2; ++end)
        for (int k = 0; k < 4; ++k) {
            const Vec3 side = (k == 0 ? u : k == 1 ? v : k == 2 ? Vec3(-u) : Vec3(-v));
            mesh.position_m.push_back((end ? b : a) + side);
            mesh.normal.push_back(side.normalized());
            const double w = end ? 0.25 : 0.75;
            mesh.joint.push_back({joint_a, joint_b, 0, 0});
            mesh.weight.push_back({w, 1 - w, 0, 0});
        }
    for (int k = 0; k < 4; ++k) {
        const int k1 = (k + 1) % 4;
        mesh.faces.push_back({base + k, base + k1, base + 4 + k1});
        mesh.faces.push_back({base + k, base + 4 + k1, base + 4 + k});
    }
}
}  // namespace

RigClip make_test_rig_clip(int frame_count, double fps, std::uint32_t seed, bool with_mesh) {
    RigClip clip;
    clip.fps = fps;
    ExportRig& rig = clip.rig;
    // name, parent, rest offset (m), rest rotation
    const auto add = [&](const char* name, int parent, Vec3 offset, Quat rotation) {
        rig.names.emplace_back(name);
        rig.parents.push_back(parent);
        rig.rest_offset_m.push_back(offset);
        rig.rest_rotation.push_back(rotation);
    };
    add("pelvis", -1, Vec3(0.1, 0.9, -0.2), turn(Vec3::UnitY(), 0.3));
    add("thigh.L", 0, Vec3(0.1, -0.05, 0), turn(Vec3::UnitX(), kPi / 2));  // its +Y down the leg
    add("chest", 0, Vec3(0, 0.3, 0), Quat::Identity());
    add("shin.L", 1, Vec3(0, 0.45, 0), turn(Vec3(1, 0, 0.2), 0.2));  // after chest: not depth-first
    add("upperarm.R", 2, Vec3(-0.2, 0.2, 0), turn(Vec3::UnitZ(), -0.6));  // A-pose
    add("hand.R", 4, Vec3(-0.3, 0, 0), Quat::Identity());
    rig.end_site_m.assign(rig.names.size(), std::nullopt);
    rig.end_site_m[5] = Vec3(-0.1, 0, 0);

    std::mt19937 random(seed);
    std::uniform_real_distribution<double> phase(0, 2 * kPi);
    std::vector<double> phases(rig.names.size() * 2);
    for (double& p : phases) p = phase(random);
    for (int f = 0; f < frame_count; ++f) {
        const double t = f / fps;
        RigFrame frame;
        for (int r = 0; r < rig.joint_count(); ++r) {
            Vec3 translation = rig.rest_offset_m[r];
            if (r == 0) translation += Vec3(0.5 * t, 0.05 * std::sin(3 * t), 0.2 * t);
            if (r == 4) translation *= 1 + 0.2 * std::sin(4 * t + phases[r]);  // stretch
            frame.translation_m.push_back(translation);
            // Up to 2.5 rad about a turning axis: Euler curves must be unwrapped.
            const Vec3 axis(std::sin(t + phases[2 * r]), 1, std::cos(t + phases[2 * r + 1]));
            frame.rotation.push_back(rig.rest_rotation[r] *
                                     turn(axis, 2.5 * std::sin(2 * t + phases[2 * r])));
        }
        clip.frames.push_back(std::move(frame));
    }
    if (with_mesh) {
        SkinnedMesh mesh;
        mesh.name = "Character";
        mesh.base_colour = Vec3(0.8, 0.3, 0.1);
        const std::vector<Eigen::Isometry3d> rest = rig_rest_world(rig);
        add_box(mesh, rest[2].translation(), rest[4].translation(), 2, 4);
        add_box(mesh, rest[4].translation(), rest[5].translation(), 4, 5);
        add_box(mesh, rest[1].translation(), rest[3].translation(), 1, 3);
        clip.mesh = std::move(mesh);
    }
    return clip;
}

}  // namespace reachdb::test
