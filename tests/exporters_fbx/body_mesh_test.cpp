#include "exporters/body_mesh.hpp"

#include <catch2/catch.hpp>
#include <map>

using namespace reachdb;

TEST_CASE("the body mesh is closed, outward facing and bound to real joints", "[exporters][mesh]") {
    const BodyMesh mesh = make_body_mesh(*make_skeleton(1.75));
    REQUIRE(mesh.vertex_ws.size() == mesh.vertex_joint.size());
    std::map<std::pair<int, int>, int> directed_edges;
    double signed_volume =
        0;  // divergence theorem over triangles fanned from each face's first vertex
    for (const auto& face : mesh.faces) {
        REQUIRE((face.size() == 3 || face.size() == 4));
        for (std::size_t k = 0; k < face.size(); ++k) {
            REQUIRE(face[k] >= 0);
            REQUIRE(face[k] < static_cast<int>(mesh.vertex_ws.size()));
            ++directed_edges[{face[k], face[(k + 1) % face.size()]}];
        }
        for (std::size_t k = 1; k + 1 < face.size(); ++k)
            signed_volume += mesh.vertex_ws[face[0]].dot(
                                 mesh.vertex_ws[face[k]].cross(mesh.vertex_ws[face[k + 1]])) /
                             6;
    }
    // Closed and consistently wound: every directed edge once, its reverse once.
    for (const auto& [edge, count] : directed_edges) {
        CHECK(count == 1);
        CHECK(directed_edges.count({edge.second, edge.first}) == 1);
    }
    CHECK(signed_volume > 0);
    for (int j : mesh.vertex_joint) CHECK((j >= 0 && j < kJointCount));
}
