reachdb_add_tests(core_tests
  body_capsules_test.cpp
  demo_motion_test.cpp
  euler_test.cpp
  forward_kinematics_test.cpp
  joint_limits_test.cpp
  pose_test.cpp
  resample_test.cpp
  retarget_test.cpp
  result_test.cpp
  skeleton_test.cpp
  utf8_test.cpp
  LIBS reachdb_core
)
