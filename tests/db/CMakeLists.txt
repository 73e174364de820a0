reachdb_add_tests(db_tests
  check_test.cpp
  concurrency_test.cpp
  durability_test.cpp
  frame_blob_test.cpp
  goal_rtree_test.cpp
  job_test.cpp
  motion_store_test.cpp
  query_test.cpp
  schema_test.cpp
  sha256_test.cpp
  sqlite_test.cpp
  training_data_test.cpp
  LIBS reachdb_db
)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(db_tests PRIVATE nlohmann_json::nlohmann_json)
# The writer the durability test kills with SIGKILL, and the real CLI it checks with.
add_executable(db_test_writer db_test_writer.cpp)
target_link_libraries(db_test_writer PRIVATE reachdb_db)
add_dependencies(db_tests db_test_writer reachdb)
target_compile_definitions(db_tests PRIVATE
  REACHDB_TEST_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  REACHDB_TEST_WRITER="$<TARGET_FILE:db_test_writer>"
  REACHDB_BINARY="$<TARGET_FILE:reachdb>")
