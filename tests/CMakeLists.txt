# One Catch2 executable per source folder, each registered with CTest.
include(Catch)
add_library(reachdb_catch_main OBJECT main.cpp)
target_link_libraries(reachdb_catch_main PUBLIC Catch2::Catch2)

# reachdb_add_tests(<name> <sources...> LIBS <libraries...>)
function(reachdb_add_tests name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS} $<TARGET_OBJECTS:reachdb_catch_main>)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} Catch2::Catch2)
  # A test that cannot run here prints REACHDB_SKIP's marker (tests/support/skip.hpp).
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES TIMEOUT 600
                       SKIP_REGULAR_EXPRESSION "REACHDB_TEST_SKIPPED")
endfunction()

# reachdb_expect(<test name> <expected exit> <regex> <executable> <args...>):
# runs the command through tests/run_expect.cmake, which checks the exit code
# and matches the output (stdout + stderr) against the regex.
function(reachdb_expect name expected regex exe)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=${exe} "-DARGS=${ARGN}" -DEXPECTED=${expected} "-DREGEX=${regex}"
            -P ${PROJECT_SOURCE_DIR}/tests/run_expect.cmake)
endfunction()

add_subdirectory(core)
add_subdirectory(blend)
add_subdirectory(blend_cli)
add_subdirectory(exporters_fbx)
add_subdirectory(exporters)
add_subdirectory(cli)
add_subdirectory(fuzz)
add_subdirectory(interop)
add_subdirectory(interop_js)
add_subdirectory(nn)
add_subdirectory(generate)
add_subdirectory(db)
add_subdirectory(db_cli)
add_subdirectory(export_cli)
add_subdirectory(mocap_cli)
add_subdirectory(preview_cli)
add_subdirectory(failure_cli)
add_subdirectory(generate_cli)
add_subdirectory(godot)
add_subdirectory(models)
add_subdirectory(retarget_cli)
add_subdirectory(sweep_cli)
add_subdirectory(slurm_cli)
add_subdirectory(train_cli)
add_subdirectory(pytorch_cli)

# CONTRIBUTING.md: one formatting style, checked (scripts/check-format; clang-format from bootstrap).
add_test(NAME style:clang-format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format)
set_tests_properties(style:clang-format PROPERTIES PASS_REGULAR_EXPRESSION "files formatted")
