# three.js (BVHLoader, FBXLoader, GLTFLoader played by an AnimationMixer in
# Node) and the Khronos glTF Validator read our files: the C++ fixture
# writers' BVH, FBX and glb against our forward kinematics, and `reachdb`'s
# own exports (docs/fbx-gltf.md, "What was verified and how").
# scripts/bootstrap installs the pinned npm packages (package-lock.json) into
# node_modules/ here; without them every test fails, none is skipped.
find_program(NODE node REQUIRED)
set(js ${CMAKE_CURRENT_SOURCE_DIR})
set(motions ${CMAKE_BINARY_DIR}/tests/interop/motions)  # interop_writer's BVH + FK
set(clips ${CMAKE_BINARY_DIR}/tests/exporters_fbx/interop)  # interop_clip_tool's FBX/glb + FK

# reachdb_js_test(<name> <fixtures> <script> <args...>). Without the npm
# packages node fails with "Cannot find package 'three'": run scripts/bootstrap.
function(reachdb_js_test name fixtures script)
  add_test(NAME ${name} COMMAND ${NODE} ${js}/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED "${fixtures}" LABELS "interop;threejs"
                       PASS_REGULAR_EXPRESSION "OK: " FAIL_REGULAR_EXPRESSION "FAILED" TIMEOUT 300)
endfunction()

foreach(motion rest demo random turning)
  reachdb_js_test(interop_js:threejs:${motion}.bvh interop_motions threejs_check.mjs
                  ${motions}/${motion}.json ${motions}/${motion}.bvh)
endforeach()
foreach(clip clip_cm_30.fbx clip_m_24.fbx clip_mesh_60.fbx clip_root_25.fbx clip_custom_45.fbx
             clip_30.glb clip_root_24.glb clip_mesh_root_30.glb)
  reachdb_js_test(interop_js:threejs:${clip} interop_clips threejs_check.mjs
                  ${clips}/reference.json ${clips}/${clip})
endforeach()

# The real binary: `reachdb skeleton` and `reachdb export` with every preset,
# the three formats of each motion in three.js, the glb files in the validator.
reachdb_js_test(interop_js:threejs:reachdb-exports "interop_motions" reachdb_exports.mjs
                $<TARGET_FILE:reachdb> $<TARGET_FILE:export_test_library>
                ${CMAKE_CURRENT_BINARY_DIR}/work ${motions}/demo.json)

# `reachdb export-model` in onnxruntime-node: the shipped chain (float16
# weights, goal from the palm, predicted changes; export-model given no model)
# and the sweep tests' tiny float32 chain (world goal, whole poses) against
# chain_reference's run_chain keyframes for 300 sampled requests.
add_executable(chain_reference chain_reference.cpp)
target_link_libraries(chain_reference PRIVATE reachdb_exporters reachdb_generate reachdb_nn)
set(onnx_work ${CMAKE_CURRENT_BINARY_DIR}/onnx)
reachdb_js_test(interop_js:onnx:shipped "" onnx_chain.mjs $<TARGET_FILE:reachdb>
                $<TARGET_FILE:chain_reference> ${PROJECT_SOURCE_DIR}/models/reach-chain.rdbn
                ${onnx_work}/shipped 300 default)
reachdb_js_test(interop_js:onnx:tiny sweep_model onnx_chain.mjs $<TARGET_FILE:reachdb>
                $<TARGET_FILE:chain_reference> ${CMAKE_BINARY_DIR}/tests/sweep_cli/out/model/model.rdbn
                ${onnx_work}/tiny 300)
set_tests_properties(interop_js:onnx:shipped interop_js:onnx:tiny PROPERTIES LABELS "interop;onnx")
