reachdb_add_tests(generate_tests
  batch_test.cpp
  min_jerk_test.cpp
  mirror_test.cpp
  naturalness_test.cpp
  reach_body_test.cpp
  body_language_test.cpp
  reach_generator_test.cpp
  reach_planner_test.cpp
  reach_sampler_test.cpp
  two_bone_ik_test.cpp
  whole_body_ik_test.cpp
  preview_png_test.cpp
  LIBS reachdb_generate reachdb_preview
)
