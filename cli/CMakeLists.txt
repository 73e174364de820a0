add_executable(reachdb
  main.cpp
  skeleton_command.cpp
  check_command.cpp
  generate_command.cpp
  progress_line.cpp
  generate_spec.cpp
  shard_option.cpp
  integer_option.cpp
  merge_command.cpp
  import_command.cpp
  info_command.cpp
  motion_filter_options.cpp
  motion_output.cpp
  query_command.cpp
  character_clip.cpp
  clip_writer.cpp
  export_command.cpp
  export_model_command.cpp
  preview_command.cpp
  view_command.cpp
  export_preset.cpp
  blend_space.cpp
  blend_space_json.cpp
  synth_command.cpp
  blend_command.cpp
  blend_examples.cpp
  clip_request.cpp
  sweep_command.cpp
  sweep_spec.cpp
  train_command.cpp
  eval_command.cpp
  dataset_command.cpp
  recipe_options.cpp
  training_source.cpp
)
target_link_libraries(reachdb PRIVATE reachdb_db reachdb_exporters reachdb_preview reachdb_viewer reachdb_generate CLI11::CLI11)
target_link_libraries(reachdb PRIVATE reachdb_nn_ik reachdb_blend reachdb_onnx)
# The model synth, sweep and eval use when given none (cli/model_option.hpp).
target_compile_definitions(reachdb PRIVATE
  REACHDB_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/models/reach-chain.rdbn")
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(reachdb PRIVATE nlohmann_json::nlohmann_json)
# cli/ is glue: parsing options, printing, looping over batches that core/
# and db/ make; none of its own code is on a hot path. At -O1 its files,
# which parse CLI11 and nlohmann/json, compile in 11 s instead of 16.5 s
# each (view_command.cpp, 2026-12-17), a third of the largest part of a
# fresh build (docs/RESULTS.md, "Build time").
target_compile_options(reachdb PRIVATE $<$<CONFIG:Release>:-O1>)
