reachdb_add_tests(blend_tests
  blend_method_test.cpp
  LIBS reachdb_blend reachdb_nn_ik
)
