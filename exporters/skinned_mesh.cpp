#include "exporters/skinned_mesh.hpp"

#include <cmath>

#include "core/text.hpp"
#include "core/utf8.hpp"

namespace reachdb {

namespace {
// Weights are stored as floats by glTF (and by most tools that made them):
// a sum this close to 1 is 1.
constexpr double kWeightSumTolerance = 1e-3;
}  // namespace

Status SkinnedMesh::validate(int joint_count) const {
    if (name.empty() || name.size() > 200)
        return Error{cat("mesh name ", quote(name), ": valid is 1 to 200 bytes")};
    REACHDB_TRY(check_utf8("mesh name", name));
    const std::string what = cat("mesh ", quote(name));
    const std::size_t n = position_m.size();
    if (n == 0) return Error{cat(what, " has no vertices: valid is at least 3")};
    if ((!normal.empty() && normal.size() != n) || joint.size() != n || weight.size() != n)
        return Error{cat(what, " has ", n, " positions, ", normal.size(), " normals, ",
                         joint.size(), " joint sets and ", weight.size(),
                         " weight sets: valid is one each per vertex (normals: or none)")};
    if (!bind_ws.empty() && bind_ws.size() != static_cast<std::size_t>(joint_count))
        return Error{cat(what, " has ", bind_ws.size(), " bind transforms for ", joint_count,
                         " joints: valid is one per joint, or none for the rest pose")};
    for (const Eigen::Isometry3d& b : bind_ws)
        if (!b.matrix().allFinite()) return Error{cat(what, ": a bind transform is not finite")};
    for (std::size_t v = 0; v < n; ++v) {
        if (!position_m[v].allFinite() || (!normal.empty() && !normal[v].allFinite()))
            return Error{cat(what, ", vertex ", v, ": position or normal is not finite")};
        double sum = 0;
        for (int k = 0; k < 4; ++k) {
            if (joint[v][k] < 0 || joint[v][k] >= joint_count)
                return Error{cat(what, ", vertex ", v, ": joint index ", joint[v][k],
                                 ": valid is 0 to ", joint_count - 1)};
            if (!(weight[v][k] >= 0))
                return Error{
                    cat(what, ", vertex ", v, ": weight ", weight[v][k], ": valid is 0 or more")};
            sum += weight[v][k];
        }
        if (std::abs(sum - 1) > kWeightSumTolerance)
            return Error{cat(what, ", vertex ", v, ": weights sum to ", sum, ": valid is 1 within ",
                             kWeightSumTolerance)};
    }
    if (faces.empty()) return Error{cat(what, " has no faces: valid is at least 1")};
    for (std::size_t f = 0; f < faces.size(); ++f) {
        if (faces[f].size() < 3)
            return Error{
                cat(what, ", face ", f, " has ", faces[f].size(), " vertices: valid is 3 or more")};
        for (int i : faces[f])
            if (i < 0 || static_cast<std::size_t>(i) >= n)
                return Error{
                    cat(what, ", face ", f, ": vertex index ", i, ": valid is 0 to ", n - 1)};
    }
    if (base_colour && !(base_colour->minCoeff() >= 0 && base_colour->maxCoeff() <= 1))
        return Error{cat(what, ": base colour is outside 0..1")};
    return Status::success();
}

}  // namespace reachdb
