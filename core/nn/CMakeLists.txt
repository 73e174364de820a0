# reachdb_nn: the network chain of the paper on Eigen + OpenMP. Knows no files.
find_package(OpenMP REQUIRED COMPONENTS CXX)
add_library(reachdb_nn
  chain_dataset.cpp
  chain_evaluation.cpp
  chain_trainer.cpp
  keyframe_spline.cpp
  mlp.cpp
  network_chain.cpp
  network_model.cpp
  normalizer.cpp
  optimizer.cpp
  synthesis.cpp
  trainer.cpp
)
target_link_libraries(reachdb_nn PUBLIC reachdb_core OpenMP::OpenMP_CXX)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 with AVX-512 (-march=native here) flags Eigen's float GEMM kernels
  # (the _mm512_unpack*_ps of its transposes) as maybe-uninitialized and its
  # small fixed-size packets as out of bounds: false positives inside Eigen.
  target_compile_options(reachdb_nn PUBLIC -Wno-maybe-uninitialized -Wno-array-bounds)
endif()
