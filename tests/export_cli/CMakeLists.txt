# `reachdb export` end to end: the real binary on real libraries (synthetic
# humanoid motions from export_test_library, BVH files imported with
# `reachdb import`), manifests validated against schemas/, Blender reading
# the three formats of the same motions (docs/export.md).
add_executable(export_test_library export_test_library.cpp)
target_link_libraries(export_test_library PRIVATE reachdb_db)
find_package(nlohmann_json 3 REQUIRED)
add_executable(clip_fk_reference clip_fk_reference.cpp)
target_link_libraries(clip_fk_reference PRIVATE reachdb_db reachdb_exporters nlohmann_json::nlohmann_json)

find_program(BLENDER blender)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(driver ${CMAKE_CURRENT_SOURCE_DIR}/export_cases.py)
set(common $<TARGET_FILE:reachdb> $<TARGET_FILE:export_test_library> ${work}
           ${PROJECT_SOURCE_DIR}/schemas/export-manifest.schema.json
           ${PROJECT_SOURCE_DIR}/tests/db_cli/fixtures/mocap_arm.bvh
           ${PROJECT_SOURCE_DIR}/tests/interop_fbx/blender_compare_formats.py)

add_test(NAME export_cli:setup COMMAND /usr/bin/python3 ${driver} setup ${common})
set_tests_properties(export_cli:setup PROPERTIES FIXTURES_SETUP export_cli_library)

foreach(case formats ids-stdin blend-space imported presets bad-arguments atomic existing-files)
  add_test(NAME export_cli:${case} COMMAND /usr/bin/python3 ${driver} ${case} ${common})
  set_tests_properties(export_cli:${case} PROPERTIES FIXTURES_REQUIRED export_cli_library TIMEOUT 600)
endforeach()

if(BLENDER)
  add_test(NAME export_cli:blender-same-positions COMMAND /usr/bin/python3 ${driver} blender ${common} ${BLENDER})
  set_tests_properties(export_cli:blender-same-positions PROPERTIES FIXTURES_REQUIRED export_cli_library
                       TIMEOUT 900)
  # scripts/blender/reachdb_nla.py on a blend-space export, checked against our FK.
  add_test(NAME export_cli:blender-nla COMMAND /usr/bin/python3 ${driver} blender-nla ${common} ${BLENDER}
                                               $<TARGET_FILE:clip_fk_reference>)
  set_tests_properties(export_cli:blender-nla PROPERTIES FIXTURES_REQUIRED export_cli_library TIMEOUT 300)
else()
  add_test(NAME export_cli:blender-same-positions COMMAND ${CMAKE_COMMAND} -E echo "blender not found: skipped")
endif()
