# Benchmark programs: run by hand, figures recorded in docs/ (not tests).
add_executable(reachdb_nn_bench nn_bench.cpp)
target_link_libraries(reachdb_nn_bench PRIVATE reachdb_nn)
