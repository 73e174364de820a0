find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(exporters_fbx_test_clip OBJECT test_clip.cpp test_rig.cpp)
target_link_libraries(exporters_fbx_test_clip PUBLIC reachdb_exporters)

reachdb_add_tests(exporters_fbx_tests
  assimp_sampling.cpp
  body_mesh_test.cpp
  fbx_binary_test.cpp
  fbx_writer_test.cpp
  gltf_writer_test.cpp
  motion_poses_test.cpp
  rig_writer_test.cpp
  $<TARGET_OBJECTS:exporters_fbx_test_clip>
  LIBS reachdb_exporters assimp::assimp nlohmann_json::nlohmann_json
)

# Interop: the tool writes the fixtures, real clients read them back.
add_executable(interop_clip_tool interop_clip_tool.cpp $<TARGET_OBJECTS:exporters_fbx_test_clip>)
target_link_libraries(interop_clip_tool PRIVATE reachdb_exporters nlohmann_json::nlohmann_json)
set(interop_dir ${CMAKE_CURRENT_BINARY_DIR}/interop)
add_test(NAME interop_fbx:write_clips COMMAND interop_clip_tool ${interop_dir})
set_tests_properties(interop_fbx:write_clips PROPERTIES FIXTURES_SETUP interop_clips)

find_program(BLENDER_EXECUTABLE blender)
set(scripts ${PROJECT_SOURCE_DIR}/tests/interop_fbx)
foreach(clip clip_cm_30.fbx clip_m_24.fbx clip_mesh_60.fbx clip_root_25.fbx clip_custom_45.fbx
             clip_30.glb clip_root_24.glb clip_mesh_root_30.glb)
  if(BLENDER_EXECUTABLE)
    add_test(NAME interop_fbx:blender:${clip}
             COMMAND ${BLENDER_EXECUTABLE} -b --factory-startup --python-exit-code 1
                     --python ${scripts}/blender_check_import.py -- ${interop_dir}/${clip}
                     ${interop_dir}/reference.json)
  else()
    # Fails: the pass expression below is never printed.
    add_test(NAME interop_fbx:blender:${clip} COMMAND ${CMAKE_COMMAND} -E echo
             "blender is not installed: run scripts/bootstrap")
  endif()
  set_tests_properties(interop_fbx:blender:${clip} PROPERTIES FIXTURES_REQUIRED interop_clips
                       PASS_REGULAR_EXPRESSION "OK: ${clip}" TIMEOUT 300)
endforeach()

# Blender's reference FBX parser (Debian ships it in the blender package).
find_file(FBX2JSON_SCRIPT fbx2json.py PATHS /usr/share/blender/scripts/addons/io_scene_fbx NO_DEFAULT_PATH)
find_program(SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
foreach(clip clip_cm_30.fbx clip_m_24.fbx clip_mesh_60.fbx clip_root_25.fbx clip_custom_45.fbx)
  if(FBX2JSON_SCRIPT AND SYSTEM_PYTHON)
    add_test(NAME interop_fbx:fbx2json:${clip}
             COMMAND ${SYSTEM_PYTHON} ${scripts}/fbx2json_check.py ${FBX2JSON_SCRIPT}
                     ${interop_dir}/${clip} ${interop_dir}/reference.json)
  else()
    add_test(NAME interop_fbx:fbx2json:${clip} COMMAND ${CMAKE_COMMAND} -E echo
             "fbx2json.py (package blender) or /usr/bin/python3 missing: run scripts/bootstrap")
  endif()
  set_tests_properties(interop_fbx:fbx2json:${clip} PROPERTIES FIXTURES_REQUIRED interop_clips
                       PASS_REGULAR_EXPRESSION "OK: ${clip}")
endforeach()

# The same motion as FBX and as glTF gives the same joints in Blender (the BVH
# file joins this list when exporters/bvh writes one; both already match FK).
if(BLENDER_EXECUTABLE)
  add_test(NAME interop_fbx:blender:fbx_equals_glb
           COMMAND ${BLENDER_EXECUTABLE} -b --factory-startup --python-exit-code 1
                   --python ${scripts}/blender_compare_formats.py -- 46 30
                   ${interop_dir}/clip_cm_30.fbx ${interop_dir}/clip_30.glb)
else()
  add_test(NAME interop_fbx:blender:fbx_equals_glb COMMAND ${CMAKE_COMMAND} -E echo
           "blender is not installed: run scripts/bootstrap")
endif()
set_tests_properties(interop_fbx:blender:fbx_equals_glb PROPERTIES FIXTURES_REQUIRED interop_clips
                     PASS_REGULAR_EXPRESSION "OK: formats agree" TIMEOUT 300)
