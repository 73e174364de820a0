# Imported mocap of a skeleton that is not reachdb's (issue 18): a CMU-style
# BVH (31 joints, 6 channels on every joint, 120 fps) made by
# mocap_setup.py, imported and exported as FBX and glb by the real `reachdb`,
# read back by Assimp, Blender, three.js and the glTF Validator, every joint
# within 0.1 mm of the BVH's own forward kinematics (docs/export.md).
find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(assimp_clip_check assimp_clip_check.cpp
                                 ${PROJECT_SOURCE_DIR}/tests/exporters_fbx/assimp_sampling.cpp)
target_include_directories(assimp_clip_check PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(assimp_clip_check PRIVATE reachdb_core assimp::assimp
                                                nlohmann_json::nlohmann_json)

set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
# Float32 keys keep the joints within a few micrometres; 0.1 mm is the bound asked for.
set(tolerance_m 1e-4)
set(files cmu_120_default.fbx cmu_120_default.glb cmu_30_default.fbx cmu_30_default.glb
          cmu_30_unreal.fbx)
list(TRANSFORM files PREPEND ${work}/ OUTPUT_VARIABLE paths)

add_test(NAME mocap_cli:setup
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mocap_setup.py $<TARGET_FILE:reachdb> ${work})
set_tests_properties(mocap_cli:setup PROPERTIES FIXTURES_SETUP mocap_clips PASS_REGULAR_EXPRESSION "OK: ")

add_test(NAME mocap_cli:assimp COMMAND assimp_clip_check ${tolerance_m} ${work}/reference.json ${paths})
set_tests_properties(mocap_cli:assimp PROPERTIES FIXTURES_REQUIRED mocap_clips PASS_REGULAR_EXPRESSION "OK: ")

find_program(NODE node REQUIRED)
add_test(NAME mocap_cli:threejs
         COMMAND ${NODE} ${PROJECT_SOURCE_DIR}/tests/interop_js/threejs_check.mjs --tolerance-m ${tolerance_m}
                 ${work}/reference.json ${paths})
set_tests_properties(mocap_cli:threejs PROPERTIES FIXTURES_REQUIRED mocap_clips LABELS "interop;threejs"
                     PASS_REGULAR_EXPRESSION "OK: " FAIL_REGULAR_EXPRESSION "FAILED" TIMEOUT 300)

# Blender on one file per format (each start costs seconds): the FBX at its own
# 120 fps, the glb resampled to 30.
find_program(BLENDER_EXECUTABLE blender)
foreach(clip cmu_120_default.fbx cmu_30_default.glb)
  if(BLENDER_EXECUTABLE)
    add_test(NAME mocap_cli:blender:${clip}
             COMMAND ${BLENDER_EXECUTABLE} -b --factory-startup --python-exit-code 1
                     --python ${PROJECT_SOURCE_DIR}/tests/interop_fbx/blender_check_import.py --
                     ${work}/${clip} ${work}/reference.json ${tolerance_m})
  else()
    add_test(NAME mocap_cli:blender:${clip} COMMAND ${CMAKE_COMMAND} -E echo
             "blender is not installed: run scripts/bootstrap")
  endif()
  set_tests_properties(mocap_cli:blender:${clip} PROPERTIES FIXTURES_REQUIRED mocap_clips
                       PASS_REGULAR_EXPRESSION "OK: ${clip}" TIMEOUT 300)
endforeach()
