#include "exporters/export_rig.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/motion.hpp"
#include "core/resample.hpp"
#include "core/text.hpp"
#include "core/utf8.hpp"

namespace reachdb {

namespace {
// A stored quaternion is unit to float precision; a larger deviation means
// the rotation was not normalised (unpack_pose renormalises within 1e-3).
constexpr double kUnitQuatTolerance = 1e-3;

bool is_unit(const Quat& q) {
    return q.coeffs().allFinite() && std::abs(q.norm() - 1) <= kUnitQuatTolerance;
}

std::string quat_text(const Quat& q) {
    return cat("(", q.w(), ", ", q.x(), ", ", q.y(), ", ", q.z(), ")");
}

Status check_name(const std::string& name, const char* what) {
    if (name.empty() || name.size() > 200)
        return Error{cat(what, " name ", quote(name), ": valid is 1 to 200 bytes")};
    for (char c : name)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
            return Error{cat(what, " name ", quote(name),
                             " has a control character: valid is printable text")};
    return check_utf8(cat(what, " name"), name);
}

// The rotation that turns the root joint's frame: +90 degrees about X.
Quat root_joint_rotation() { return axis_rotation(0, kPi / 2); }
}  // namespace

Status ExportRig::validate() const {
    const std::size_t n = names.size();
    if (n == 0 || n > static_cast<std::size_t>(kRigMaxJoints))
        return Error{cat("rig has ", n, " joints: valid is 1 to ", kRigMaxJoints)};
    if (parents.size() != n || rest_offset_m.size() != n || rest_rotation.size() != n ||
        (!end_site_m.empty() && end_site_m.size() != n))
        return Error{cat("rig of ", n, " joint names has ", parents.size(), " parents, ",
                         rest_offset_m.size(), " rest offsets, ", rest_rotation.size(),
                         " rest rotations and ", end_site_m.size(),
                         " end sites: valid is one each (end sites: or none)")};
    std::set<std::string_view> seen;
    for (std::size_t r = 0; r < n; ++r) {
        REACHDB_TRY(check_name(names[r], "joint"));
        if (!seen.insert(names[r]).second)
            return Error{
                cat("joint name ", quote(names[r]), " is used twice: valid are unique names")};
        if (parents[r] < -1 || parents[r] >= static_cast<int>(r))
            return Error{cat("joint ", quote(names[r]), " has parent index ", parents[r],
                             ": valid is -1 or an earlier joint (below ", r, ")")};
        if (!rest_offset_m[r].allFinite())
            return Error{cat("joint ", quote(names[r]), ": rest offset is not finite")};
        if (!is_unit(rest_rotation[r]))
            return Error{
                cat("joint ", quote(names[r]), ": rest rotation ", quat_text(rest_rotation[r]),
                    " is not a unit quaternion: valid is |q| = 1 within ", kUnitQuatTolerance)};
        if (!end_site_m.empty() && end_site_m[r] && !end_site_m[r]->allFinite())
            return Error{cat("joint ", quote(names[r]), ": end site is not finite")};
    }
    return Status::success();
}

Status RigClip::validate() const {
    REACHDB_TRY(rig.validate());
    if (mesh) {
        REACHDB_TRY(mesh->validate(rig.joint_count()));
        if (std::find(rig.names.begin(), rig.names.end(), mesh->name) != rig.names.end())
            return Error{cat("mesh name ", quote(mesh->name),
                             " is a joint's name too: valid is a name of its own")};
    }
    if (!valid_fps(fps))
        return Error{cat("frame rate ", fps, " fps: valid is above 0 and at most ", kMaxFps)};
    if (frames.empty()) return Error{"clip has 0 frames: valid is at least 1"};
    const std::size_t n = rig.names.size();
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const RigFrame& frame = frames[f];
        if (frame.translation_m.size() != n || frame.rotation.size() != n)
            return Error{cat("frame ", f, " has ", frame.translation_m.size(), " translations and ",
                             frame.rotation.size(), " rotations: valid is one per joint (", n,
                             ")")};
        for (std::size_t r = 0; r < n; ++r) {
            if (!frame.translation_m[r].allFinite())
                return Error{cat("frame ", f, ", joint ", printable(rig.names[r]),
                                 ": translation is not finite")};
            if (!is_unit(frame.rotation[r]))
                return Error{cat("frame ", f, ", joint ", printable(rig.names[r]), ": rotation ",
                                 quat_text(frame.rotation[r]),
                                 " is not a unit quaternion: valid is |q| = 1 within ",
                                 kUnitQuatTolerance)};
        }
    }
    return Status::success();
}

bool translation_animated(const RigClip& clip, int r) {
    if (clip.rig.parents[r] < 0) return true;
    return std::any_of(clip.frames.begin(), clip.frames.end(), [&](const RigFrame& f) {
        return f.translation_m[r] != clip.rig.rest_offset_m[r];
    });
}

Result<RigClip> with_root_joint(RigClip clip) {
    ExportRig& rig = clip.rig;
    if (std::find(rig.names.begin(), rig.names.end(), kRootJointName) != rig.names.end())
        return Error{cat("rig has a joint named '", kRootJointName,
                         "' already: valid is a rig without one for the root joint option")};
    const Quat turn = root_joint_rotation();
    const Quat undo = turn.conjugate();
    // The top joints' transforms in the root's frame: the turn undone.
    for (int r = 0; r < rig.joint_count(); ++r)
        if (rig.parents[r] < 0) {
            rig.rest_offset_m[r] = undo * rig.rest_offset_m[r];
            rig.rest_rotation[r] = undo * rig.rest_rotation[r];
        }
    const auto first_top = static_cast<std::size_t>(
        std::find(rig.parents.begin(), rig.parents.end(), -1) - rig.parents.begin());
    for (RigFrame& f : clip.frames) {
        // On the ground below the first top joint (world space, metres).
        const Vec3 ground(f.translation_m[first_top].x(), 0, f.translation_m[first_top].z());
        for (int r = 0; r < rig.joint_count(); ++r)
            if (rig.parents[r] < 0) {
                f.translation_m[r] = undo * (f.translation_m[r] - ground);
                f.rotation[r] = undo * f.rotation[r];
            }
        f.translation_m.insert(f.translation_m.begin(), ground);
        f.rotation.insert(f.rotation.begin(), turn);
    }
    for (int& p : rig.parents) ++p;  // -1 (a top joint) becomes 0, the root
    rig.names.insert(rig.names.begin(), kRootJointName);
    rig.parents.insert(rig.parents.begin(), -1);
    rig.rest_offset_m.insert(rig.rest_offset_m.begin(), Vec3::Zero());
    rig.rest_rotation.insert(rig.rest_rotation.begin(), turn);
    if (!rig.end_site_m.empty()) rig.end_site_m.insert(rig.end_site_m.begin(), std::nullopt);
    if (clip.mesh) {
        for (auto& joints : clip.mesh->joint)
            for (int& j : joints) ++j;
        if (!clip.mesh->bind_ws.empty()) {
            Eigen::Isometry3d root_ws = Eigen::Isometry3d::Identity();
            root_ws.rotate(turn);
            clip.mesh->bind_ws.insert(clip.mesh->bind_ws.begin(), root_ws);
        }
    }
    return clip;
}

void turn_joint_frame(RigClip& clip, int r, const Quat& turn) {
    ExportRig& rig = clip.rig;
    const Quat undo = turn.conjugate();
    rig.rest_rotation[r] = rig.rest_rotation[r] * turn;
    for (RigFrame& f : clip.frames) f.rotation[r] = f.rotation[r] * turn;
    for (int c = r + 1; c < rig.joint_count(); ++c) {
        if (rig.parents[c] != r) continue;
        rig.rest_offset_m[c] = undo * rig.rest_offset_m[c];
        rig.rest_rotation[c] = undo * rig.rest_rotation[c];
        for (RigFrame& f : clip.frames) {
            f.translation_m[c] = undo * f.translation_m[c];
            f.rotation[c] = undo * f.rotation[c];
        }
    }
    if (!rig.end_site_m.empty() && rig.end_site_m[r]) rig.end_site_m[r] = undo * *rig.end_site_m[r];
    if (clip.mesh && !clip.mesh->bind_ws.empty()) clip.mesh->bind_ws[r].rotate(turn);
}

std::vector<Vec3> rig_world_positions(const ExportRig& rig, const RigFrame& frame) {
    std::vector<Vec3> position(rig.names.size());
    std::vector<Quat> rotation(rig.names.size());
    for (int r = 0; r < rig.joint_count(); ++r) {
        const int p = rig.parents[r];
        if (p < 0) {
            position[r] = frame.translation_m[r];
            rotation[r] = frame.rotation[r];
        } else {
            position[r] = position[p] + rotation[p] * frame.translation_m[r];
            rotation[r] = rotation[p] * frame.rotation[r];
        }
    }
    return position;
}

std::vector<Eigen::Isometry3d> rig_rest_world(const ExportRig& rig) {
    std::vector<Eigen::Isometry3d> world(rig.names.size());
    for (int r = 0; r < rig.joint_count(); ++r) {
        Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
        local.translate(rig.rest_offset_m[r]);
        local.rotate(rig.rest_rotation[r]);
        world[r] = rig.parents[r] < 0 ? local : world[rig.parents[r]] * local;
    }
    return world;
}

std::vector<Eigen::Isometry3d> mesh_bind_world(const RigClip& clip) {
    if (clip.mesh && !clip.mesh->bind_ws.empty()) return clip.mesh->bind_ws;
    return rig_rest_world(clip.rig);
}

std::vector<RigFrame> resample_rig_frames(std::span<const RigFrame> in, double fps_in,
                                          double fps_out) {
    if (in.size() < 2 || fps_in == fps_out) return {in.begin(), in.end()};
    std::vector<RigFrame> out;
    for (const ResampleStep& step : resample_steps(in.size(), fps_in, fps_out)) {
        const RigFrame& a = in[step.k];
        const RigFrame& b = in[step.k + 1];
        RigFrame f;
        for (std::size_t r = 0; r < a.rotation.size(); ++r) {
            f.translation_m.push_back((1 - step.a) * a.translation_m[r] +
                                      step.a * b.translation_m[r]);
            f.rotation.push_back(a.rotation[r].slerp(step.a, b.rotation[r]).normalized());
        }
        out.push_back(std::move(f));
    }
    return out;
}

}  // namespace reachdb
