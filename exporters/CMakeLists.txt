# reachdb_exporters: file formats (BVH, FBX, glTF) on top of core.
add_library(reachdb_exporters
  atomic_file.cpp
  body_mesh.cpp
  bvh.cpp
  bvh_humanoid.cpp
  export_rig.cpp
  fbx_binary.cpp
  fbx_scene.cpp
  fbx_writer.cpp
  gltf_writer.cpp
  model_file.cpp
  motion_poses.cpp
)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(reachdb_exporters PUBLIC reachdb_core reachdb_nn PRIVATE nlohmann_json::nlohmann_json)

# reachdb_preview: PNG pictures of motions (cairo), for docs and inspection.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(reachdb_preview preview_png.cpp)
target_link_libraries(reachdb_preview PUBLIC reachdb_exporters PRIVATE PkgConfig::CAIRO)
