# Benchmark programs: run by hand, figures recorded in docs/ (not tests).
add_executable(db_bench db_bench.cpp)
target_link_libraries(db_bench PRIVATE reachdb_db)
