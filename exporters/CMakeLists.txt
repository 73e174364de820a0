# reachdb_exporters: file formats (BVH, FBX, glTF) on top of core.
add_library(reachdb_exporters
  atomic_file.cpp
  model_file.cpp
)
target_link_libraries(reachdb_exporters PUBLIC reachdb_core reachdb_nn)
