reachdb_add_tests(nn_tests
  character_resolve_test.cpp
  chain_test.cpp
  chain_dataset_test.cpp
  hand_loss_test.cpp
  keyframe_spline_test.cpp
  mlp_test.cpp
  post_processing_test.cpp
  model_file_test.cpp
  synthesis_test.cpp
  trainer_test.cpp
  LIBS reachdb_nn reachdb_nn_ik reachdb_exporters
)
