# `reachdb synth` and `reachdb sweep`, the real binary on real library files,
# with a tiny chain trained on motions of the real `reachdb generate`: the
# clip read back, a grid stored exactly, kill -9 + resume = one run, query
# and export of a sweep, one-line errors for bad specs.
find_program(SQLITE3_SHELL sqlite3 REQUIRED)
add_executable(sweep_test_tool sweep_test_tool.cpp)
target_link_libraries(sweep_test_tool PRIVATE reachdb_db reachdb_exporters reachdb_nn)
set(exe $<TARGET_FILE:reachdb>)
set(tool $<TARGET_FILE:sweep_test_tool>)
set(work ${CMAKE_CURRENT_BINARY_DIR}/out)
set(script ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli_test.sh)

add_test(NAME sweep_cli:model COMMAND sh ${script} model ${exe} ${tool} ${SQLITE3_SHELL} ${work}/model)
set_tests_properties(sweep_cli:model PROPERTIES FIXTURES_SETUP sweep_model TIMEOUT 300)
foreach(mode synth grid interrupt shards query-export)
  add_test(NAME sweep_cli:${mode} COMMAND sh ${script} ${mode} ${exe} ${tool} ${SQLITE3_SHELL} ${work}/${mode})
  set_tests_properties(sweep_cli:${mode} PROPERTIES FIXTURES_REQUIRED sweep_model TIMEOUT 300)
endforeach()

# reachdb_sweep_error(<name> <regex> <args...>): exit 2 and one line naming the value.
function(reachdb_sweep_error name regex)
  reachdb_expect(sweep_cli:${name} 2 "${regex}" ${exe} ${ARGN})
endfunction()
set(never ${work}/never.db)
set(m --model ${work}/model/model.rdbn)
set(ok_goals --goal-x=-0.3 --goal-y 1.1 --goal-z 0.4)
# --random 0 would silently run the grid.
reachdb_sweep_error(random-0 "^reachdb: --random: 0 is invalid: valid is a count of 1 to 100000000 \\(leave --random out for the grid\\)\n$"
  sweep ${never} ${m} --random 0 --heights 1.7 --velocities 1 ${ok_goals})
reachdb_sweep_error(seed-overflow "^reachdb: --seed: 99999999999999999999 is invalid: valid is 0 to 9223372036854775807\n$"
  sweep ${never} ${m} --random 5 --seed 99999999999999999999 --heights 1.7 --velocities 1 ${ok_goals})
reachdb_sweep_error(step-0 "^reachdb: --heights '1.5:1.8:0' is invalid: STEP 0 must be above 0\n$"
  sweep ${never} ${m} --heights 1.5:1.8:0 --velocities 1 ${ok_goals})
reachdb_sweep_error(max-below-min "^reachdb: --velocities '2:1:0.5' is invalid: MAX 1 is below MIN 2\n$"
  sweep ${never} ${m} --heights 1.7 --velocities 2:1:0.5 ${ok_goals})
reachdb_sweep_error(nan "^reachdb: --goal-y 'nan': 'nan' is not a finite number\n$"
  sweep ${never} ${m} --heights 1.7 --velocities 1 --goal-x=-0.3 --goal-y nan --goal-z 0.4)
reachdb_sweep_error(height-out "^reachdb: --heights value 2.3 is out of range: valid is 1.4 to 2.1 m\n$"
  sweep ${never} ${m} --heights 1.8,2.3 --velocities 1 ${ok_goals})
reachdb_sweep_error(velocity-0 "^reachdb: --velocities value 0 is out of range: valid is above 0 to 5 m/s\n$"
  sweep ${never} ${m} --heights 1.7 --velocities 0,1 ${ok_goals})
reachdb_sweep_error(range-in-grid "^reachdb: --goal-z '0.3:0.5' is a range: a grid needs MIN:MAX:STEP .*\n$"
  sweep ${never} ${m} --heights 1.7 --velocities 1 --goal-x=-0.3 --goal-y 1.1 --goal-z 0.3:0.5)
reachdb_sweep_error(too-many "^reachdb: the sweep has 1030301 motions, more than 100000: check the steps, or pass --yes\n$"
  sweep ${never} ${m} --heights 1.7 --velocities 1 --goal-x=-0.5:0.5:0.01 --goal-y 0:1:0.01 --goal-z 0:1:0.01)
reachdb_sweep_error(bad-quat "^reachdb: --goal-rot '1,1,0,0' has length 1.41421: valid is a unit quaternion W,X,Y,Z\n$"
  sweep ${never} ${m} --heights 1.7 --velocities 1 ${ok_goals} --goal-rot 1,1,0,0)
reachdb_sweep_error(missing-goal "^reachdb: --goal-z is required\n$"
  sweep ${never} ${m} --heights 1.7 --velocities 1 --goal-x=-0.3 --goal-y 1.1)
reachdb_sweep_error(synth-extension "^reachdb: -o 'clip.txt' has extension '.txt': valid are .bvh, .fbx, .glb\n$"
  synth ${work}/model/model.rdbn --goal=-0.3,1.1,0.4 -o clip.txt)
reachdb_sweep_error(synth-bad-goal "^reachdb: --goal '0.3,1.1' is invalid: valid is X,Y,Z in metres\n$"
  synth ${work}/model/model.rdbn --goal=0.3,1.1 -o clip.bvh)
# synth's messages name synth's options (they named the sweep's --heights, --goal-x).
reachdb_sweep_error(synth-height "^reachdb: --height value 3 is out of range: valid is 1.4 to 2.1 m\n$"
  synth ${work}/model/model.rdbn --height 3 --goal=-0.3,1.1,0.4 -o clip.bvh)
reachdb_sweep_error(synth-velocity "^reachdb: --velocity value 9 is out of range: valid is above 0 to 5 m/s\n$"
  synth ${work}/model/model.rdbn --velocity 9 --goal=-0.3,1.1,0.4 -o clip.bvh)
reachdb_sweep_error(synth-goal-x "^reachdb: --goal X value 5 is out of range: valid is -3 to 3 m\n$"
  synth ${work}/model/model.rdbn --goal=5,1.1,0.4 -o clip.bvh)
reachdb_sweep_error(synth-fps "^reachdb: --fps 1001 is out of range: valid is above 0 to 1000 frames/s\n$"
  synth ${work}/model/model.rdbn --fps 1001 --goal=-0.3,1.1,0.4 -o clip.bvh)
# --shard as generate takes it.
reachdb_sweep_error(bad-shard "^reachdb: --shard '3/2' is invalid: valid is K/N with 0 <= K < N <= 1000000\n$"
  sweep ${never} ${m} --heights 1.7 --velocities 1 ${ok_goals} --shard 3/2)
reachdb_sweep_error(bad-shard-zero "^reachdb: --shard '0/0' is invalid: valid is K/N with 0 <= K < N <= 1000000\n$"
  sweep ${never} ${m} --heights 1.7 --velocities 1 ${ok_goals} --shard 0/0)
reachdb_sweep_error(bad-shard-text "^reachdb: --shard 'half' is invalid: valid is K/N with 0 <= K < N <= 1000000\n$"
  sweep ${never} ${m} --heights 1.7 --velocities 1 ${ok_goals} --shard half)
# A missing file is the file system refusing (ErrorKind::kIo): exit 3.
reachdb_expect(sweep_cli:missing-model 3 "^reachdb: .*absent.rdbn.*\n$" ${exe}
  sweep ${never} --model ${work}/absent.rdbn --heights 1.7 --velocities 1 ${ok_goals})

# The spec's grammar, grid order and canonical JSON without the binary.
find_package(nlohmann_json 3 REQUIRED)
reachdb_add_tests(sweep_cli_tests sweep_spec_test.cpp ${PROJECT_SOURCE_DIR}/cli/sweep_spec.cpp
  ${PROJECT_SOURCE_DIR}/cli/shard_option.cpp
  LIBS reachdb_db reachdb_generate CLI11::CLI11 nlohmann_json::nlohmann_json)
