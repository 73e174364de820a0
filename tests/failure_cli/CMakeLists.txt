# What the real binary leaves behind when it fails or is killed
# (docs/failure-model.md): one-line errors instead of aborts, no litter,
# kill -9 at random moments and a re-run that completes the work.
find_program(SQLITE3_SHELL sqlite3 REQUIRED)
set(exe $<TARGET_FILE:reachdb>)
set(work ${CMAKE_CURRENT_BINARY_DIR}/out)
set(script ${CMAKE_CURRENT_SOURCE_DIR}/failure_cli_test.sh)
# The tiny chain of tests/sweep_cli (fixture sweep_model).
set(model ${CMAKE_BINARY_DIR}/tests/sweep_cli/out/model/model.rdbn)

function(failure_cli_case mode)
  add_test(NAME failure_cli:${mode} COMMAND sh ${script} ${mode} ${exe} ${SQLITE3_SHELL} ${work}/${mode} ${ARGN})
  set_tests_properties(failure_cli:${mode} PROPERTIES TIMEOUT 600)
endfunction()
failure_cli_case(utf8-door)
failure_cli_case(utf8-stored $<TARGET_FILE:export_test_library>)
failure_cli_case(generate-huge)
failure_cli_case(litter ${model})
set_tests_properties(failure_cli:litter PROPERTIES FIXTURES_REQUIRED sweep_model)
failure_cli_case(export-kill $<TARGET_FILE:db_test_writer>)
failure_cli_case(merge-kill)

# A folder given as the model: one line, exit 2 (libstdc++ threw ios_failure).
set(folder ${CMAKE_CURRENT_BINARY_DIR})
set(folder_regex "^reachdb: \"[^\n]*failure_cli\" is a folder: valid is a network model file [(].rdbn[)]\n$")
reachdb_expect(failure_cli:synth-model-folder 2 "${folder_regex}" ${exe}
  synth ${folder} --goal=-0.3,1.1,0.4 -o ${work}/never.bvh)
reachdb_expect(failure_cli:sweep-model-folder 2 "${folder_regex}" ${exe}
  sweep ${work}/never.db --model ${folder} --heights 1.7 --velocities 1 --goal-x=-0.3 --goal-y 1.1 --goal-z 0.4)
reachdb_expect(failure_cli:eval-model-folder 2 "${folder_regex}" ${exe}
  eval ${work}/never.db --model ${folder})
# --hidden inside the widths' range but past the memory bound: refused before any work.
reachdb_expect(failure_cli:train-hidden-too-big 2
  "^reachdb: hidden layers of 4294967296 weights between them are too many: valid is at most 100000000 [(]e.g. 800,600 holds 480000[)]\n$"
  ${exe} train ${work}/never.db -o ${work}/never.rdbn --hidden 65536,65536)
