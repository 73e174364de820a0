# reachdb_exporters: every file format reachdb reads and writes, on top of
# core (which knows no files or formats): the clip formats (BVH reader and
# writer, FBX, glb), the network model and checkpoint files (.rdbn, beside the
# other parsers with their fuzz targets), the export folder (clip names,
# manifest.json, StagedFolder) and whole-or-nothing file writes (atomic_file).
add_library(reachdb_exporters
  atomic_file.cpp
  dataset_folder.cpp
  body_mesh.cpp
  bvh.cpp
  bvh_humanoid.cpp
  bvh_rig.cpp
  character_reader.cpp
  mapping_file.cpp
  clip_names.cpp
  export_manifest.cpp
  godot_import.cpp
  export_rig.cpp
  fbx_binary.cpp
  fbx_scene.cpp
  fbx_writer.cpp
  gltf_writer.cpp
  humanoid_rig.cpp
  model_file.cpp
  motion_poses.cpp
  npy_file.cpp
  owned_temp.cpp
  skinned_mesh.cpp
  staged_folder.cpp
)
find_package(nlohmann_json 3 REQUIRED)
# Assimp reads users' characters (character_reader.cpp).
find_package(assimp REQUIRED)
target_link_libraries(reachdb_exporters PUBLIC reachdb_core reachdb_nn nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp)

# reachdb_onnx: the network chain as one ONNX graph for engine runtimes
# (`reachdb export-model`, docs/onnx.md), on the protobuf classes of Debian's
# libonnx-dev. libonnx-dev's config names protobuf::libprotobuf without
# finding it; both GLOBAL, so tests/exporters reads the files back with
# libonnx's checker.
find_package(Protobuf REQUIRED GLOBAL)
find_package(ONNX CONFIG REQUIRED GLOBAL)
add_library(reachdb_onnx onnx_chain.cpp onnx_graph.cpp)
target_link_libraries(reachdb_onnx PUBLIC reachdb_exporters PRIVATE onnx_proto)

# reachdb_preview: PNG pictures of motions (cairo), for docs and inspection.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(reachdb_preview preview_png.cpp)
target_link_libraries(reachdb_preview PUBLIC reachdb_exporters PRIVATE PkgConfig::CAIRO)

# reachdb_viewer: the self-contained HTML page of `reachdb view`, with three.js
# r111 and its OrbitControls from Debian's libjs-three built in (no download
# at build or view time; scripts/bootstrap installs the package).
set(REACHDB_THREE_DIR /usr/share/javascript/three CACHE PATH "libjs-three: three.min.js, examples/js")
set(viewer_assets ${CMAKE_CURRENT_SOURCE_DIR}/viewer_page.html ${REACHDB_THREE_DIR}/three.min.js
                  ${REACHDB_THREE_DIR}/examples/js/controls/OrbitControls.js)
foreach(asset ${viewer_assets})
  if(NOT EXISTS ${asset})
    message(FATAL_ERROR "${asset} not found: install Debian's libjs-three (scripts/bootstrap)")
  endif()
endforeach()
# The assets go in by the assembler's .incbin, which a compiler cache does not
# see: that one file is compiled without the launcher, so an edited page is
# never a stale cache hit.
add_library(reachdb_viewer_assets OBJECT viewer_assets.cpp)
target_include_directories(reachdb_viewer_assets PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(reachdb_viewer_assets PROPERTIES CXX_COMPILER_LAUNCHER "")
set_source_files_properties(viewer_assets.cpp PROPERTIES OBJECT_DEPENDS "${viewer_assets}")
target_compile_definitions(reachdb_viewer_assets PRIVATE
  REACHDB_VIEWER_PAGE_HTML="${CMAKE_CURRENT_SOURCE_DIR}/viewer_page.html"
  REACHDB_THREE_JS="${REACHDB_THREE_DIR}/three.min.js"
  REACHDB_ORBIT_CONTROLS_JS="${REACHDB_THREE_DIR}/examples/js/controls/OrbitControls.js")
add_library(reachdb_viewer viewer_html.cpp $<TARGET_OBJECTS:reachdb_viewer_assets>)
target_link_libraries(reachdb_viewer PUBLIC reachdb_exporters)
