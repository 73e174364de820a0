# Real clients read our BVH: Assimp (C++, in-process) and Blender 3.4
# (headless), each compared with our forward kinematics within 1 mm; and our
# reader reads what Blender's exporter writes.
find_package(assimp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_program(BLENDER blender REQUIRED)

add_library(reachdb_interop_motions STATIC interop_motions.cpp)
target_link_libraries(reachdb_interop_motions PUBLIC reachdb_exporters)

reachdb_add_tests(interop_tests
  assimp_test.cpp
  LIBS reachdb_interop_motions assimp::assimp
)

add_executable(interop_writer interop_writer.cpp)
target_link_libraries(interop_writer PRIVATE reachdb_interop_motions nlohmann_json::nlohmann_json)

set(interop_out ${CMAKE_CURRENT_BINARY_DIR}/motions)
add_test(NAME interop:write-motions COMMAND interop_writer ${interop_out})
set_tests_properties(interop:write-motions PROPERTIES FIXTURES_SETUP interop_motions)
add_test(NAME interop:blender
  COMMAND ${BLENDER} -b --factory-startup --python-exit-code 1
          --python ${CMAKE_CURRENT_SOURCE_DIR}/blender_check.py -- ${interop_out})
set_tests_properties(interop:blender PROPERTIES
  FIXTURES_REQUIRED interop_motions FIXTURES_SETUP blender_exports TIMEOUT 300
  PASS_REGULAR_EXPRESSION "blender_check: 4 motions, all within tolerance"
  FAIL_REGULAR_EXPRESSION "FAILED|Traceback")

# Our reader on what Blender's exporter wrote back from those imports.
add_executable(blender_export_check blender_export_check.cpp)
target_link_libraries(blender_export_check PRIVATE reachdb_exporters nlohmann_json::nlohmann_json)
add_test(NAME interop:read-blender-export COMMAND blender_export_check ${interop_out})
set_tests_properties(interop:read-blender-export PROPERTIES
  FIXTURES_REQUIRED "interop_motions;blender_exports"
  PASS_REGULAR_EXPRESSION "blender_export_check: 4 motions, all within tolerance")
