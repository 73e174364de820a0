# Fuzz harnesses of the parsers: the BVH reader and the network model /
# checkpoint reader. Each is replayed over its seed corpus in every build,
# and is a libFuzzer binary with REACHDB_FUZZ=ON (clang only; see scripts/fuzz).
file(GLOB bvh_corpus CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/bvh/*.bvh)
add_executable(bvh_fuzz_replay bvh_fuzz.cpp replay_main.cpp)
target_link_libraries(bvh_fuzz_replay PRIVATE reachdb_exporters)
add_test(NAME fuzz:bvh-corpus COMMAND bvh_fuzz_replay ${bvh_corpus})
set_tests_properties(fuzz:bvh-corpus PROPERTIES PASS_REGULAR_EXPRESSION "no failure" TIMEOUT 120)

# Model seeds are written by a program (always the current file version).
add_executable(model_fuzz_seeds model_seeds.cpp)
target_link_libraries(model_fuzz_seeds PRIVATE reachdb_exporters)
target_include_directories(model_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR})
add_executable(model_fuzz_replay model_fuzz.cpp replay_main.cpp)
target_link_libraries(model_fuzz_replay PRIVATE reachdb_exporters)
set(model_seeds ${CMAKE_CURRENT_BINARY_DIR}/model-seeds)
add_test(NAME fuzz:model-seeds COMMAND model_fuzz_seeds ${model_seeds})
add_test(NAME fuzz:model-corpus COMMAND model_fuzz_replay ${model_seeds})
set_tests_properties(fuzz:model-seeds PROPERTIES FIXTURES_SETUP model_seeds)
set_tests_properties(fuzz:model-corpus PROPERTIES FIXTURES_REQUIRED model_seeds
  PASS_REGULAR_EXPRESSION "2 inputs, no failure" TIMEOUT 120)

if(REACHDB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "REACHDB_FUZZ needs clang: configure with CXX=clang++")
  endif()
  # Coverage instrumentation and ASan for the code under test, not only the harness.
  foreach(lib reachdb_core reachdb_nn reachdb_exporters)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address)
    target_link_options(${lib} INTERFACE -fsanitize=address)
  endforeach()
  foreach(target bvh model)
    add_executable(${target}_fuzz ${target}_fuzz.cpp)
    target_compile_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address)
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address)
    target_link_libraries(${target}_fuzz PRIVATE reachdb_exporters)
  endforeach()
endif()
