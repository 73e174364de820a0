# reachdb_generate: the ground-truth reach generator (IK, planning, timing).
# Knows no files or databases, like core.
find_package(ompl REQUIRED)
find_package(Threads REQUIRED)
add_library(reachdb_generate
  batch.cpp
  body_language.cpp
  lean_toward.cpp
  clearance.cpp
  min_jerk.cpp
  motion_metrics.cpp
  naturalness.cpp
  reach_body.cpp
  reach_generator.cpp
  reach_planner.cpp
  reach_sampler.cpp
  reach_timing.cpp
  two_bone_ik.cpp
  whole_body_ik.cpp
)
# omplConfig.cmake also lists the Boost development symlinks (libboost-*-dev,
# not installed); libompl.so itself carries its Boost dependencies, so link it alone.
find_library(REACHDB_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS} REQUIRED)
target_link_libraries(reachdb_generate PUBLIC reachdb_core PRIVATE ${REACHDB_OMPL_LIBRARY} Threads::Threads)
target_include_directories(reachdb_generate SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
