# One Catch2 executable per source folder, each registered with CTest.
include(Catch)
add_library(reachdb_catch_main OBJECT main.cpp)
target_link_libraries(reachdb_catch_main PUBLIC Catch2::Catch2)

# reachdb_add_tests(<name> <sources...> LIBS <libraries...>)
function(reachdb_add_tests name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS} $<TARGET_OBJECTS:reachdb_catch_main>)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} Catch2::Catch2)
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(core)
add_subdirectory(exporters_fbx)
add_subdirectory(exporters)
add_subdirectory(cli)
add_subdirectory(fuzz)
add_subdirectory(interop)
