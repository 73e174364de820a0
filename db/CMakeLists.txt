# reachdb_db: the SQLite motion library on top of core.
add_library(reachdb_db INTERFACE)
target_link_libraries(reachdb_db INTERFACE reachdb_core)
