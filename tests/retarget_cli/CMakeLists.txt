# Issue 18 end to end: characters made by Blender (a Mixamo rig in T-pose
# with fingers, as FBX, glb and Collada, a UE5-mannequin rig in A-pose with twist bones and other
# proportions, a CMU-named BVH skeleton), each retargeted by the real
# `reachdb synth --character`, the clips read back by Blender and Assimp: the
# hand's end within 1 mm of the goal at the last frame and the feet planted.
# A rig whose forearm no convention names is refused; a mapping file fixes it.
find_package(assimp REQUIRED)
find_program(BLENDER blender REQUIRED)

set(chars ${CMAKE_CURRENT_BINARY_DIR}/characters)
set(clips ${CMAKE_CURRENT_BINARY_DIR}/clips)
file(MAKE_DIRECTORY ${clips})
set(reachdb $<TARGET_FILE:reachdb>)
add_test(NAME retarget:make-characters
  COMMAND ${BLENDER} -b --factory-startup --python-exit-code 1
          --python ${CMAKE_CURRENT_SOURCE_DIR}/make_characters.py -- ${chars})
set_tests_properties(retarget:make-characters PROPERTIES FIXTURES_SETUP retarget_characters
  TIMEOUT 300 PASS_REGULAR_EXPRESSION "make_characters: done" FAIL_REGULAR_EXPRESSION "Traceback")

add_executable(assimp_check_retarget assimp_check_retarget.cpp)
target_link_libraries(assimp_check_retarget PRIVATE assimp::assimp)

# One goal every character reaches: ahead, right of the body, below the shoulder.
set(goal "-0.25,1.05,0.40")
set(goal_json "[-0.25, 1.05, 0.40]")
set(fps 30)
# character file, its right hand bone, its foot bones
set(cases
  "mixamo.fbx|mixamorig:RightHand|mixamorig:LeftFoot,mixamorig:RightFoot"
  "mixamo.glb|mixamorig:RightHand|mixamorig:LeftFoot,mixamorig:RightFoot"
  "mixamo.dae|mixamorig:RightHand|mixamorig:LeftFoot,mixamorig:RightFoot"
  "ue5.fbx|hand_r|foot_l,foot_r"
  "ue5.glb|hand_r|foot_l,foot_r"
  "cmu.bvh|RightHand|LeftFoot,RightFoot")
set(formats bvh fbx glb)
set(checks "")
foreach(case ${cases})
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 character)
  list(GET parts 1 hand)
  list(GET parts 2 feet)
  string(REPLACE "," "\", \"" feet_json "${feet}")
  foreach(format ${formats})
    set(clip ${clips}/${character}.${format})
    add_test(NAME retarget:synth:${character}:${format}
      COMMAND ${reachdb} synth --character ${chars}/${character} --reach-point hand-end
              --goal=${goal} --fps ${fps} -o ${clip})
    set_tests_properties(retarget:synth:${character}:${format} PROPERTIES
      FIXTURES_REQUIRED retarget_characters FIXTURES_SETUP retarget_clips
      PASS_REGULAR_EXPRESSION "on [^ ]+: hand to goal")
    add_test(NAME retarget:assimp:${character}:${format}
      COMMAND assimp_check_retarget ${clip} ${hand} ${goal} ${feet})
    set_tests_properties(retarget:assimp:${character}:${format} PROPERTIES
      FIXTURES_REQUIRED retarget_clips PASS_REGULAR_EXPRESSION "OK")
    # The skin travels with the clip in FBX and glb; BVH has none (nor has cmu.bvh).
    set(meshes 1)
    if(format STREQUAL "bvh" OR character STREQUAL "cmu.bvh")
      set(meshes 0)
    endif()
    string(APPEND checks "${sep}{\"clip\": \"${clip}\", \"hand\": \"${hand}\", \"goal\": ${goal_json}, \"feet\": [\"${feet_json}\"], \"fps\": ${fps}, \"meshes\": ${meshes}}")
    set(sep ",\n ")
  endforeach()
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/checks.json "[${checks}]\n")
add_test(NAME retarget:blender
  COMMAND ${BLENDER} -b --factory-startup --python-exit-code 1
          --python ${CMAKE_CURRENT_SOURCE_DIR}/blender_check_retarget.py
          -- ${CMAKE_CURRENT_BINARY_DIR}/checks.json)
set_tests_properties(retarget:blender PROPERTIES FIXTURES_REQUIRED retarget_clips TIMEOUT 300
  PASS_REGULAR_EXPRESSION "clips OK" FAIL_REGULAR_EXPRESSION "FAIL|Traceback")

# three.js (tests/interop_js) plays the same clips.
find_program(NODE node REQUIRED)
add_test(NAME retarget:threejs
  COMMAND ${NODE} ${PROJECT_SOURCE_DIR}/tests/interop_js/retarget_check.mjs
          ${CMAKE_CURRENT_BINARY_DIR}/checks.json)
set_tests_properties(retarget:threejs PROPERTIES FIXTURES_REQUIRED retarget_clips TIMEOUT 300
  PASS_REGULAR_EXPRESSION "OK: " FAIL_REGULAR_EXPRESSION "FAILED")

# export --character: a library motion in the three formats, the manifest
# against the schema, each clip read back by Assimp.
add_test(NAME retarget:export
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/export_character.py ${reachdb}
          $<TARGET_FILE:assimp_check_retarget> ${PROJECT_SOURCE_DIR}/schemas/export-manifest.schema.json
          ${chars} ${CMAKE_CURRENT_BINARY_DIR}/export)
set_tests_properties(retarget:export PROPERTIES FIXTURES_REQUIRED retarget_characters TIMEOUT 300
  PASS_REGULAR_EXPRESSION "OK: export --character" FAIL_REGULAR_EXPRESSION "FAILED|Traceback")

# The forearm no convention names: refused with the missing joint and the
# name expected, then mapped by a file.
reachdb_expect(retarget:missing-forearm 2
  "ue5_elbow.glb: the character has no bone for RightForeArm \\(the nearest convention, Unreal UE5 mannequin, names them lowerarm_r\\): name them in a mapping file, --mapping FILE"
  ${reachdb} synth --character ${chars}/ue5_elbow.glb --goal=${goal} -o ${clips}/refused.bvh)
reachdb_expect(retarget:mapping-fixes-forearm 0 "RightForeArm +->  elbow_r"
  ${reachdb} synth --character ${chars}/ue5_elbow.glb
  --mapping ${CMAKE_CURRENT_SOURCE_DIR}/elbow_mapping.json --goal=${goal} -o ${clips}/mapped.bvh)
reachdb_expect(retarget:mapping-unknown-joint 2
  "is not a reachdb joint: valid are Hips, Spine"
  ${reachdb} synth --character ${chars}/ue5_elbow.glb
  --mapping ${CMAKE_CURRENT_SOURCE_DIR}/bad_mapping.json --goal=${goal} -o ${clips}/bad.bvh)
reachdb_expect(retarget:height-from-character 2
  "--height excludes --character" ${reachdb} synth --character ${chars}/cmu.bvh --height 1.8
  --goal=${goal} -o ${clips}/height.bvh)
reachdb_expect(retarget:not-a-character 2 "is not a character file reachdb reads: valid are"
  ${reachdb} synth --character ${CMAKE_CURRENT_SOURCE_DIR}/elbow_mapping.json --goal=${goal}
  -o ${clips}/no.bvh)
set_tests_properties(retarget:missing-forearm retarget:mapping-fixes-forearm
  retarget:mapping-unknown-joint retarget:height-from-character PROPERTIES
  FIXTURES_REQUIRED retarget_characters)
