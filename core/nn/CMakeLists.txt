# reachdb_nn: the network chain of the paper on Eigen + OpenMP. Knows no files.
find_package(OpenMP REQUIRED COMPONENTS CXX)
add_library(reachdb_nn
  affine.cpp
  block_product.cpp
  chain_dataset.cpp
  chain_evaluation.cpp
  chain_trainer.cpp
  hand_loss.cpp
  keyframe_spline.cpp
  mlp.cpp
  network_chain.cpp
  network_model.cpp
  normalizer.cpp
  optimizer.cpp
  synthesis.cpp
  thread_chooser.cpp
  trainer.cpp
)
# reachdb_generate for the timing rule the ground truth is made with.
target_link_libraries(reachdb_nn PUBLIC reachdb_core reachdb_generate OpenMP::OpenMP_CXX)

# The synthesis post-processing on the generator's whole-body IK.
add_library(reachdb_nn_ik character_resolve.cpp ik_correction.cpp measured_synthesis.cpp
  synthesis_evaluation.cpp)
target_link_libraries(reachdb_nn_ik PUBLIC reachdb_nn reachdb_generate)
