add_executable(reachdb
  main.cpp
  skeleton_command.cpp
)
target_link_libraries(reachdb PRIVATE reachdb_db reachdb_exporters CLI11::CLI11)
