reachdb_add_tests(exporters_tests
  bvh_test.cpp
  npy_file_test.cpp
  onnx_chain_test.cpp
  LIBS reachdb_onnx onnx
)
