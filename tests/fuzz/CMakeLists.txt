# The BVH reader's fuzz harness: replayed over the seed corpus in every build,
# and a libFuzzer binary with REACHDB_FUZZ=ON (clang only; see scripts/fuzz).
file(GLOB bvh_corpus CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/*.bvh)
add_executable(bvh_fuzz_replay bvh_fuzz.cpp replay_main.cpp)
target_link_libraries(bvh_fuzz_replay PRIVATE reachdb_exporters)
add_test(NAME fuzz:bvh-corpus COMMAND bvh_fuzz_replay ${bvh_corpus})
set_tests_properties(fuzz:bvh-corpus PROPERTIES PASS_REGULAR_EXPRESSION "no failure" TIMEOUT 120)

if(REACHDB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "REACHDB_FUZZ needs clang: configure with CXX=clang++")
  endif()
  # Coverage instrumentation and ASan for the code under test, not only the harness.
  foreach(lib reachdb_core reachdb_exporters)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address)
    target_link_options(${lib} INTERFACE -fsanitize=address)
  endforeach()
  add_executable(bvh_fuzz bvh_fuzz.cpp)
  target_compile_options(bvh_fuzz PRIVATE -fsanitize=fuzzer,address)
  target_link_options(bvh_fuzz PRIVATE -fsanitize=fuzzer,address)
  target_link_libraries(bvh_fuzz PRIVATE reachdb_exporters)
endif()
