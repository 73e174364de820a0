reachdb_add_tests(exporters_tests
  bvh_test.cpp
  LIBS reachdb_exporters
)
