# reachdb_core: math, skeleton, kinematics. Knows no files, formats or databases.
add_library(reachdb_core
  body_capsules.cpp
  character_rig.cpp
  demo_motion.cpp
  euler.cpp
  forward_kinematics.cpp
  joint_mapping.cpp
  joint_limits.cpp
  limit_projection.cpp
  mirror.cpp
  pose.cpp
  postures.cpp
  resample.cpp
  retarget.cpp
  skeleton.cpp
  utf8.cpp
)
target_include_directories(reachdb_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(reachdb_core PUBLIC Eigen3::Eigen)
add_subdirectory(nn)
