# The real reachdb binary run by CTest: messages and exit codes.
set(reachdb_exe $<TARGET_FILE:reachdb>)
set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${cli_out})

add_test(NAME cli:version COMMAND ${reachdb_exe} --version)
set_tests_properties(cli:version PROPERTIES PASS_REGULAR_EXPRESSION "^reachdb ${PROJECT_VERSION}")

# Every command in workflow order, one line each (issue 17).
set(help_list "Subcommands:\n")
foreach(command generate train eval dataset synth blend sweep query info export export-model preview view import merge check skeleton)
  string(APPEND help_list "  ${command} +[^\n]+\n")
endforeach()
add_test(NAME cli:help COMMAND ${reachdb_exe} --help)
set_tests_properties(cli:help PROPERTIES PASS_REGULAR_EXPRESSION "${help_list}")

add_test(NAME cli:skeleton-help COMMAND ${reachdb_exe} skeleton --help)
set_tests_properties(cli:skeleton-help PROPERTIES PASS_REGULAR_EXPRESSION "--height.*--demo-motion")

# Bad input: one line naming the value and what is valid, exit code 2. Each
# check is two tests: the message, and the exit code (WILL_FAIL: non-zero).
function(reachdb_cli_error name regex)
  add_test(NAME cli:${name} COMMAND ${reachdb_exe} ${ARGN})
  set_tests_properties(cli:${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}")
  add_test(NAME cli:${name}-exit-2
    COMMAND ${CMAKE_COMMAND} -DEXE=${reachdb_exe} "-DARGS=${ARGN}" -DEXPECTED=2
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
endfunction()

reachdb_cli_error(bad-height "^reachdb: body height 3 m is out of range: valid is 1.4 to 2.1 m\n$"
  skeleton --height 3 -o ${cli_out}/never.bvh)
reachdb_cli_error(bad-fps "^reachdb: --fps 0 is out of range: valid is 1 to 1000\n$"
  skeleton --fps 0 -o ${cli_out}/never.bvh)
reachdb_cli_error(bad-units "^reachdb: --units: mm not in [{]cm,m[}]\n$"
  skeleton --units mm -o ${cli_out}/never.bvh)
reachdb_cli_error(unknown-option "^reachdb: The following argument was not expected: --frobnicate\n$"
  skeleton --frobnicate -o ${cli_out}/never.bvh)
reachdb_cli_error(missing-output "^reachdb: --output is required\n$" skeleton --height 1.8)
reachdb_cli_error(output-is-directory "^reachdb: output \"[^\n]*\" is a directory: valid is a file path\n$"
  skeleton -o ${cli_out})
reachdb_cli_error(output-folder-missing "does not exist"
  skeleton -o ${cli_out}/no/such/folder/x.bvh)

# The file system refusing is exit 3 (cli/exit_codes.hpp), not bad input.
# As root chmod stops nothing, so the writes go where no one can create a
# file: /proc.
reachdb_expect(cli:output-not-writable-exit-3 3 "^reachdb: cannot write in \"/proc\": [^\n]*\n$"
  ${reachdb_exe} skeleton -o /proc/reachdb-never.bvh)

# Successful writes, then the file is checked for its header and frame count.
add_test(NAME cli:skeleton-write COMMAND ${reachdb_exe} skeleton --height 1.80 -o ${cli_out}/skeleton.bvh)
set_tests_properties(cli:skeleton-write PROPERTIES
  PASS_REGULAR_EXPRESSION "wrote .*skeleton.bvh [(]1 frame, cm[)]" FIXTURES_SETUP cli_skeleton)
add_test(NAME cli:skeleton-file
  COMMAND ${CMAKE_COMMAND} -DFILE=${cli_out}/skeleton.bvh "-DEXPECT=^HIERARCHY\nROOT Hips.*Frames: 1\n"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_file.cmake)
set_tests_properties(cli:skeleton-file PROPERTIES FIXTURES_REQUIRED cli_skeleton)

add_test(NAME cli:demo-motion-write
  COMMAND ${reachdb_exe} skeleton --height 1.80 --demo-motion --units m --fps 24 -o ${cli_out}/demo.bvh)
set_tests_properties(cli:demo-motion-write PROPERTIES
  PASS_REGULAR_EXPRESSION "[(]37 frames, m[)]" FIXTURES_SETUP cli_demo)
add_test(NAME cli:demo-motion-file
  COMMAND ${CMAKE_COMMAND} -DFILE=${cli_out}/demo.bvh "-DEXPECT=ROOT Hips\n[{]\n\tOFFSET 0.000000 0.000000 0.000000\n.*Frames: 37\nFrame Time: 0.04166666667\n"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_file.cmake)
set_tests_properties(cli:demo-motion-file PROPERTIES FIXTURES_REQUIRED cli_demo)

# The old root OFFSET form (the rest Hips, 0.545 H) on request (docs/bvh.md).
add_test(NAME cli:rest-root-offset-write
  COMMAND ${reachdb_exe} skeleton --height 1.80 --bvh-root-offset rest -o ${cli_out}/rest-offset.bvh)
set_tests_properties(cli:rest-root-offset-write PROPERTIES
  PASS_REGULAR_EXPRESSION "wrote .*rest-offset.bvh" FIXTURES_SETUP cli_rest_offset)
add_test(NAME cli:rest-root-offset-file
  COMMAND ${CMAKE_COMMAND} -DFILE=${cli_out}/rest-offset.bvh "-DEXPECT=ROOT Hips\n[{]\n\tOFFSET 0.000000 98.100000 0.000000\n"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_file.cmake)
set_tests_properties(cli:rest-root-offset-file PROPERTIES FIXTURES_REQUIRED cli_rest_offset)
reachdb_cli_error(bad-root-offset
  "^reachdb: --bvh-root-offset: unknown BVH root offset 'hips': valid are zero, rest\n$"
  skeleton --bvh-root-offset hips -o ${cli_out}/never.bvh)

# Another writer holds the library: exit 4 (try again later).
add_test(NAME cli:library-busy-exit-4
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/busy_library.py ${reachdb_exe} ${cli_out}/busy)
set_tests_properties(cli:library-busy-exit-4 PROPERTIES TIMEOUT 120)

# --json on every command, progress lines on a terminal (issue 17).
find_program(SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME cli:json-and-progress
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/json_and_progress_test.sh ${reachdb_exe} ${SYSTEM_PYTHON3}
          ${cli_out}/json_and_progress ${CMAKE_BINARY_DIR}/tests/retarget_cli/characters)
set_tests_properties(cli:json-and-progress PROPERTIES TIMEOUT 300
  FIXTURES_REQUIRED retarget_characters)

# export-model (docs/onnx.md): a file that is not .onnx is refused before the
# model is read; a missing model is the environment's fault (3).
reachdb_expect(cli:export-model-extension 2 "^reachdb: -o '[^\n]*/chain.txt' has extension '.txt': valid is .onnx\n$"
  ${reachdb_exe} export-model -o ${cli_out}/chain.txt)
reachdb_expect(cli:export-model-missing 3 "^reachdb: .*absent.rdbn.*\n$"
  ${reachdb_exe} export-model ${cli_out}/absent.rdbn -o ${cli_out}/chain.onnx)
