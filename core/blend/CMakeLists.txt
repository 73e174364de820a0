# reachdb_blend: classic motion blending of example motions (knn, rbf,
# barycentric over CGAL's Delaunay tetrahedralisation) and the generator as
# makers of motions beside the chain. Knows no files.
find_package(CGAL REQUIRED)
add_library(reachdb_blend
  barycentric_blend.cpp
  blend_method.cpp
  example_set.cpp
  generator_maker.cpp
  knn_blend.cpp
  rbf_blend.cpp
)
target_link_libraries(reachdb_blend PUBLIC reachdb_nn reachdb_generate PRIVATE CGAL::CGAL)
