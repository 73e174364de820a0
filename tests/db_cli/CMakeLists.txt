# The real reachdb binary on real libraries: query, info, check, import.
find_program(SQLITE3_SHELL sqlite3 REQUIRED)
set(exe $<TARGET_FILE:reachdb>)
set(out ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${out})
set(lib ${out}/library.db)

# reachdb_db_cli(<name> <expected exit> <regex> <args...>)
function(reachdb_db_cli name expected regex)
  reachdb_expect(db_cli:${name} ${expected} "${regex}" ${exe} ${ARGN})
  set_tests_properties(db_cli:${name} PROPERTIES FIXTURES_REQUIRED db_cli_library)
endfunction()

# 200 synthetic motions with 5 dense frames, written as a job by the test
# writer (a re-run resumes the finished job: nothing more is written).
# A fresh library every run: the writer resumes a finished job in an old one.
add_test(NAME db_cli:clean-library COMMAND ${CMAKE_COMMAND} -E rm -f ${lib} ${lib}-wal ${lib}-shm)
add_test(NAME db_cli:make-library COMMAND $<TARGET_FILE:db_test_writer> ${lib} 50 4 5)
set_tests_properties(db_cli:clean-library PROPERTIES FIXTURES_SETUP db_cli_clean)
set_tests_properties(db_cli:make-library PROPERTIES FIXTURES_SETUP db_cli_library
  FIXTURES_REQUIRED db_cli_clean)

reachdb_db_cli(query-table 0 "^ *id  source +height_m  velocity_mps.*distance_m\n.*\n8 motions\n$"
  query ${lib} --height 1.5:1.95 --velocity 0.5:2.0 --goal-near 0.4,1.2,0.5 --k 8 --max-goal-error 0.02)
reachdb_db_cli(query-json 0 "^\\[\n  {\n    \"id\": [0-9]+,\n    \"source\": \"ground-truth\""
  query ${lib} --goal-near 0,1.2,0.4 --radius 0.5 --json)
reachdb_db_cli(query-csv 0 "^id,source,hand,skeleton_id,created_at,height_m,.*,straightness,uncorrected_goal_error_m,uncorrected_rotation_error_rad,uncorrected_foot_slide_m,head_goal_angle_rad,peak_speed_mps,end_speed_mps\n[0-9]+,ground-truth,(right|left),"
  query ${lib} --goal-box=-0.5,0.5,0:0.5,1.5,0.8 --order velocity --desc --csv)
reachdb_db_cli(query-hand 0 "^4\n8\n12\n$" query ${lib} --hand left --limit 3 --ids)
reachdb_db_cli(query-hand-near 0 "\n8 motions\n$" query ${lib} --hand right --goal-near 0.4,1.2,0.5 --k 8)
reachdb_db_cli(query-uncorrected 0 "\n50 motions\n$" query ${lib} --range uncorrected-goal-error=0:1)
reachdb_db_cli(query-negative-bound 2 "^reachdb: --max-goal-error -1 is invalid: valid is 0 or more\n$" query ${lib} --max-goal-error=-1)
reachdb_db_cli(query-bad-hand 2 "^reachdb: --hand: hand 'both' is unknown: valid are right, left\n$" query ${lib} --hand both)
reachdb_db_cli(query-ids 0 "^1\n2\n3\n$" query ${lib} --limit 3 --ids)
reachdb_db_cli(query-range 0 "\n[0-9]+ motions\n$" query ${lib} --range jerk=:20 --range seed=10:50 --min-clearance 0)
reachdb_db_cli(query-unknown-field 2 "^reachdb: unknown query field 'colour': valid are id, height, velocity"
  query ${lib} --range colour=1:2)
reachdb_db_cli(query-unknown-order 2 "^reachdb: --order: unknown query field 'speed'" query ${lib} --order speed)
reachdb_db_cli(query-nan 2 "^reachdb: --height 'nan' is not a finite number\n$" query ${lib} --height nan:1.8)
reachdb_db_cli(query-bad-point 2 "^reachdb: --goal-near '1,2' is not a point: valid is X,Y,Z in metres\n$"
  query ${lib} --goal-near 1,2 --k 3)
reachdb_db_cli(query-near-needs-one 2 "^reachdb: --goal-near needs exactly one of --radius or --k\n$"
  query ${lib} --goal-near 1,2,3)
reachdb_db_cli(query-bad-source 2 "valid are ground-truth, network, imported" query ${lib} --source mocap)
reachdb_db_cli(query-two-formats 2 "excludes" query ${lib} --json --csv)
# A missing library is the file system refusing (ErrorKind::kIo): exit 3.
reachdb_db_cli(query-missing 3 "^reachdb: library '.*missing.db' does not exist\n$" query ${out}/missing.db)
reachdb_db_cli(query-not-library 2 "is not a reachdb library \\(file is not a database\\)"
  query ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
reachdb_db_cli(info 0 "schema version 8, 200 motions\n  ground-truth: 200\n.*  right hand: 150\n  left hand: 50\n.*goal-error \\(m\\) +200 .*uncorrected-foot-slide \\(m\\) +50 .*jobs: \n  1  db_test_writer  200 of 200 items done"
  info ${lib})
reachdb_db_cli(info-json 0 "\"motions\": 200,\n  \"by_source\": {\n    \"ground-truth\": 200" info ${lib} --json)
reachdb_db_cli(check-ok 0 "ok \\(200 motions, 3200 frames checked\\)" check ${lib})

# Damaged copies: check names the problem and exits 1, or 2 when the file
# cannot be opened as a library.
function(reachdb_db_damage name expected regex)
  add_test(NAME db_cli:${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=${exe} -DSQLITE3=${SQLITE3_SHELL} -DLIBRARY=${lib}
            -DWORK=${out}/${name}.db -DEXPECTED=${expected} "-DREGEX=${regex}" ${ARGN}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/damage_and_check.cmake)
  set_tests_properties(db_cli:${name} PROPERTIES FIXTURES_REQUIRED db_cli_library)
endfunction()
reachdb_db_damage(check-quaternion 1 "motion 3: goal rotation is not a unit quaternion\n.*PROBLEMS FOUND"
  -DMODE=sql "-DSQL=UPDATE motions SET goal_qw = 2 WHERE id = 3")
reachdb_db_damage(check-blob-size 1 "motion 4: frames: frame BLOB of 20 bytes does not match its header"
  -DMODE=sql "-DSQL=UPDATE motion_frames SET frames = substr(frames, 1, 20) WHERE motion_id = 4")
reachdb_db_damage(check-frame-count 1 "motion 5: row says 6 frames, BLOB holds 5"
  -DMODE=sql "-DSQL=UPDATE motions SET frame_count = 6 WHERE id = 5")
reachdb_db_damage(check-infinite 1 "motion 6: velocity_mps is not a finite number"
  -DMODE=sql "-DSQL=UPDATE motions SET velocity_mps = 9e999 WHERE id = 6")
# A skeleton offset made inf (float32 0x7f800000) and one 1000 m long (0x447a0000 = 1000 as float32).
reachdb_db_damage(check-skeleton-offset 1 "skeleton 1 joint 'Hips': offset inf .* m is invalid: valid is finite as a 32-bit float and at most 100 m long\n.*skeleton 1 joint 'Spine': offset 1000 .*PROBLEMS FOUND"
  -DMODE=sql "-DSQL=UPDATE skeletons SET offsets = CAST(substr(offsets, 1, 12) || X'0000807F' || substr(offsets, 17, 8) || X'00007A44' || substr(offsets, 29) AS BLOB) WHERE id = 1")
reachdb_db_damage(check-truncated 2 "^reachdb: library .* is damaged \\(database disk image is malformed\\)"
  -DMODE=truncate -DBYTES=8192)
reachdb_db_damage(check-header-only 2 "^reachdb: library .* is damaged" -DMODE=truncate -DBYTES=60)

# A library on a read-only file system: read where only reading, a clear exit 3 where writing.
add_test(NAME db_cli:read-only-file-system
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/read_only_library.sh ${exe} ${out}/read-only)
# Terminal control bytes from a file are escaped in the message that quotes them.
add_test(NAME db_cli:control-bytes-escaped
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/control_bytes.sh ${exe} ${out}/control-bytes)
# An older library: refused by readers with the way out, migrated by check --migrate.
add_test(NAME db_cli:check-migrate
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/migrate_old_library.sh ${exe} ${SQLITE3_SHELL}
          ${PROJECT_SOURCE_DIR}/tests/db/fixtures/library_v4.sql ${out}/check-migrate)
# --sweep selects by name (also a name like "1"), --sweep-id by id.
add_test(NAME db_cli:sweep-by-name
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sweep_by_name.sh ${exe} ${SQLITE3_SHELL} ${out}/sweep-by-name)
# A path beginning "file:" is a file name, not an SQLite URI (it used to open "lit.db").
add_test(NAME db_cli:file-prefix-literal
  COMMAND sh -c "rm -rf uri && mkdir uri && cd uri && \"$1\" generate file:lit.db --count 3 --threads 1 --quiet && test -e file:lit.db && test ! -e lit.db && \"$1\" info file:lit.db" sh ${exe}
  WORKING_DIRECTORY ${out})
set_tests_properties(db_cli:file-prefix-literal PROPERTIES PASS_REGULAR_EXPRESSION "motions")

# BVH of a different skeleton: imported with its hierarchy, bytes unchanged.
add_test(NAME db_cli:import-roundtrip
  COMMAND ${CMAKE_COMMAND} -DEXE=${exe} -DSQLITE3=${SQLITE3_SHELL} -DWORK=${out}/imported.db
          -DBVH=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/mocap_arm.bvh
          -P ${CMAKE_CURRENT_SOURCE_DIR}/import_roundtrip.cmake)
# 1e308 cm is finite as a double and inf as the stored float32: refused after the conversion.
reachdb_expect(db_cli:import-huge-offset 2 "^reachdb: .*huge_offset.bvh: skeleton joint 'Chest' offset 0 inf 0 m is invalid: valid is finite as a 32-bit float and at most 100 m long\n$"
  ${exe} import ${out}/huge-offset.db ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/huge_offset.bvh)
reachdb_db_cli(import-bad-file 2 "^reachdb: .*bad-nan.bvh: line 20: frame 1: expected a finite number"
  import ${out}/never.db ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/bvh/bad-nan.bvh)
