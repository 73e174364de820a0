# Benchmark programs: run by hand, figures recorded in docs/ (not tests).
add_executable(db_bench db_bench.cpp)
target_link_libraries(db_bench PRIVATE reachdb_db)
add_executable(reachdb_nn_bench nn_bench.cpp)
target_link_libraries(reachdb_nn_bench PRIVATE reachdb_nn)
add_executable(generate_bench generate_bench.cpp)
target_link_libraries(generate_bench PRIVATE reachdb_generate)
add_executable(generate_strip generate_strip.cpp)
target_link_libraries(generate_strip PRIVATE reachdb_generate reachdb_preview)
