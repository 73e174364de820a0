# reachdb_db: the SQLite motion library on top of core.
find_package(SQLite3 REQUIRED)
add_library(reachdb_db
  catalog.cpp
  frame_blob.cpp
  goal_rtree.cpp
  goal_sphere.cpp
  imported_clip.cpp
  job.cpp
  library.cpp
  library_check.cpp
  library_info.cpp
  model_metrics.cpp
  model_registry.cpp
  motion_columns.cpp
  motion_store.cpp
  provenance.cpp
  query.cpp
  schema.cpp
  sha256.cpp
  sqlite.cpp
  training_data.cpp
)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(reachdb_db PUBLIC reachdb_core reachdb_nn SQLite::SQLite3 PRIVATE nlohmann_json::nlohmann_json)
