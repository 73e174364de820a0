# `reachdb generate` and `reachdb merge`, the real binary on real library
# files: determinism (seed, threads, batch size), shards merged = one run,
# kill -9 + resume = one run, and one-line errors for bad options.
find_program(SQLITE3_SHELL sqlite3 REQUIRED)
set(exe $<TARGET_FILE:reachdb>)
set(work ${CMAKE_CURRENT_BINARY_DIR}/out)

# hand_check: each motion's palm ends on its stored goal (the left palm for left-hand motions).
add_executable(generate_cli_hand_check hand_check.cpp)
target_link_libraries(generate_cli_hand_check PRIVATE reachdb_db reachdb_core)

foreach(mode same-seed shards interrupt hands concurrent)
  add_test(NAME generate_cli:${mode}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/generate_cli_test.sh ${mode} ${exe} ${SQLITE3_SHELL} ${work}/${mode}
            $<TARGET_FILE:generate_cli_hand_check>)
  set_tests_properties(generate_cli:${mode} PROPERTIES TIMEOUT 600)
endforeach()

# reachdb_generate_error(<name> <regex> <args...>): exit 2 and one line naming the value.
function(reachdb_generate_error name regex)
  reachdb_expect(generate_cli:${name} 2 "${regex}" ${exe} ${ARGN})
endfunction()
set(never ${work}/never.db)
reachdb_generate_error(height-3m "^reachdb: height range 1.5 to 3 m is invalid: valid is within .* m, min <= max\n$"
  generate ${never} --count 10 --heights 1.5:3:0.1)
reachdb_generate_error(velocity-negative "^reachdb: velocity range -1 to 2 m/s is invalid: valid is within .*\n$"
  generate ${never} --count 10 --velocity=-1:2)
reachdb_generate_error(count-0 "^reachdb: --count: 0 is invalid: valid is 1 to 1000000000000\n$"
  generate ${never} --count 0)
reachdb_generate_error(count-negative "^reachdb: --count: -1 is invalid: valid is 1 to 1000000000000\n$"
  generate ${never} --count=-1)
# Beyond 64 bits: CLI11 alone clamps it to 9223372036854775807 without a word.
reachdb_generate_error(seed-overflow "^reachdb: --seed: 99999999999999999999 is invalid: valid is 0 to 9223372036854775807\n$"
  generate ${never} --count 10 --seed 99999999999999999999)
reachdb_generate_error(count-overflow "^reachdb: --count: 99999999999999999999 is invalid: valid is 1 to 1000000000000\n$"
  generate ${never} --count 99999999999999999999)
# Integer columns are JSON integers, exactly: a seed above 2^53 is not rounded to a double.
file(MAKE_DIRECTORY ${work})
set(big_seed_lib ${work}/big-seed.db)
add_test(NAME generate_cli:big-seed-clean COMMAND ${CMAKE_COMMAND} -E rm -f ${big_seed_lib} ${big_seed_lib}-wal ${big_seed_lib}-shm)
reachdb_expect(generate_cli:big-seed-library 0 "" ${exe} generate ${big_seed_lib} --count 6 --seed 9007199254740993 --threads 1 --quiet)
set_tests_properties(generate_cli:big-seed-clean PROPERTIES FIXTURES_SETUP generate_big_seed_clean)
set_tests_properties(generate_cli:big-seed-library PROPERTIES FIXTURES_SETUP generate_big_seed
  FIXTURES_REQUIRED generate_big_seed_clean)
reachdb_expect(generate_cli:query-json-integers 0 "\"frames\": [0-9]+,\n    \"model_id\": null,\n    \"sweep_id\": 1,\n    \"seed\": 9007199254740993,"
  ${exe} query ${big_seed_lib} --limit 1 --json)
reachdb_expect(generate_cli:query-csv-integers 0 ",[0-9]+,,1,9007199254740993,"
  ${exe} query ${big_seed_lib} --limit 1 --csv)
set_tests_properties(generate_cli:query-json-integers generate_cli:query-csv-integers
  PROPERTIES FIXTURES_REQUIRED generate_big_seed)
reachdb_generate_error(nan-height "^reachdb: --heights 'nan' is not a finite number\n$"
  generate ${never} --count 10 --heights nan:2.0)
reachdb_generate_error(nan-fps "^reachdb: --fps nan is not a finite number\n$"
  generate ${never} --count 10 --fps nan)
reachdb_generate_error(bad-shard "^reachdb: --shard '3/2' is invalid: valid is K/N with 0 <= K < N <= 1000000\n$"
  generate ${never} --count 10 --shard 3/2)
reachdb_generate_error(bad-range "^reachdb: --velocity '1' is not MIN:MAX in m/s\n$"
  generate ${never} --count 10 --velocity 1)
reachdb_generate_error(bad-hand "^reachdb: --hand 'up' is invalid: valid is right, left or both\n$"
  generate ${never} --count 10 --hand up)
# A missing part is the file system refusing (ErrorKind::kIo): exit 3.
reachdb_expect(generate_cli:merge-missing-part 3 "^reachdb: .*missing.db' does not exist\n$" ${exe}
  merge ${work}/merged-never.db ${work}/missing.db)

# The option checks and shard bounds without the binary.
find_package(nlohmann_json 3 REQUIRED)
reachdb_add_tests(generate_cli_tests generate_spec_test.cpp ${PROJECT_SOURCE_DIR}/cli/generate_spec.cpp
  ${PROJECT_SOURCE_DIR}/cli/shard_option.cpp
  LIBS reachdb_db reachdb_generate CLI11::CLI11 nlohmann_json::nlohmann_json)
