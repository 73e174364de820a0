# reachdb_exporters: every file format reachdb reads and writes, on top of
# core (which knows no files or formats): the clip formats (BVH reader and
# writer, FBX, glb), the network model and checkpoint files (.rdbn, beside the
# other parsers with their fuzz targets), the export folder (clip names,
# manifest.json, StagedFolder) and whole-or-nothing file writes (atomic_file).
add_library(reachdb_exporters
  atomic_file.cpp
  body_mesh.cpp
  bvh.cpp
  bvh_humanoid.cpp
  clip_names.cpp
  export_manifest.cpp
  godot_import.cpp
  export_rig.cpp
  fbx_binary.cpp
  fbx_scene.cpp
  fbx_writer.cpp
  gltf_writer.cpp
  model_file.cpp
  motion_poses.cpp
  owned_temp.cpp
  staged_folder.cpp
)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(reachdb_exporters PUBLIC reachdb_core reachdb_nn nlohmann_json::nlohmann_json)

# reachdb_preview: PNG pictures of motions (cairo), for docs and inspection.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(reachdb_preview preview_png.cpp)
target_link_libraries(reachdb_preview PUBLIC reachdb_exporters PRIVATE PkgConfig::CAIRO)
