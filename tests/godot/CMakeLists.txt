# Godot 3.2.3 (Debian godot3, headless under Xvfb) reads what `reachdb
# export --preset godot` writes: the glb clips imported with their .import
# sidecars match our forward kinematics within 1 mm, and the AnimationTree
# that scripts/godot/reachdb_blend_tree.gd builds from the manifest plays
# each clip at its own point and blends between them (docs/export.md).
find_program(GODOT godot3)
find_program(XVFB_RUN xvfb-run)
set(driver ${CMAKE_CURRENT_SOURCE_DIR}/godot_cases.py)
set(common $<TARGET_FILE:reachdb> $<TARGET_FILE:export_test_library> $<TARGET_FILE:clip_fk_reference>
           ${CMAKE_CURRENT_BINARY_DIR}/work ${GODOT} ${XVFB_RUN})
if(GODOT AND XVFB_RUN)
  add_test(NAME godot:import COMMAND /usr/bin/python3 ${driver} setup ${common})
  set_tests_properties(godot:import PROPERTIES FIXTURES_SETUP godot_project TIMEOUT 120)
  foreach(case clips-match-fk blend-tree)
    add_test(NAME godot:${case} COMMAND /usr/bin/python3 ${driver} ${case} ${common})
    set_tests_properties(godot:${case} PROPERTIES FIXTURES_REQUIRED godot_project TIMEOUT 120)
  endforeach()
else()
  add_test(NAME godot:import COMMAND ${CMAKE_COMMAND} -E echo "godot3 or xvfb-run not found: run scripts/bootstrap")
  set_tests_properties(godot:import PROPERTIES WILL_FAIL TRUE)
endif()
