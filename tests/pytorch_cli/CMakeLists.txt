# `reachdb dataset` and the PyTorch trainer of python/ (docs/pytorch.md): the
# real binary on a library made by the real `reachdb generate`, Debian's
# torch under /usr/bin/python3 and /usr/bin/torchrun (2 gloo processes).
find_program(SQLITE3_SHELL sqlite3 REQUIRED)
find_program(SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
find_program(SYSTEM_TORCHRUN torchrun PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(exe $<TARGET_FILE:reachdb>)
set(work ${CMAKE_CURRENT_BINARY_DIR}/out)
set(script ${CMAKE_CURRENT_SOURCE_DIR}/pytorch_cli_test.sh)

# One library and its dataset folder for the tests below.
foreach(mode library dataset reachdb-model ddp)
  add_test(NAME pytorch_cli:${mode}
    COMMAND sh ${script} ${mode} ${exe} ${SQLITE3_SHELL} ${SYSTEM_PYTHON3} ${SYSTEM_TORCHRUN}
            ${PROJECT_SOURCE_DIR}/python ${work})
  set_tests_properties(pytorch_cli:${mode} PROPERTIES TIMEOUT 600)
  if(mode STREQUAL library)
    set_tests_properties(pytorch_cli:${mode} PROPERTIES FIXTURES_SETUP pytorch_library)
  else()
    set_tests_properties(pytorch_cli:${mode} PROPERTIES FIXTURES_REQUIRED pytorch_library)
  endif()
endforeach()

set(never ${work}/never)
reachdb_expect(pytorch_cli:missing-library 3 "^reachdb: library '.*missing.db' does not exist\n$"
  ${exe} dataset ${work}/missing.db -o ${never})
reachdb_expect(pytorch_cli:bad-inputs 2 "^reachdb: --inputs 'mixed' is invalid: valid is ground-truth or chained\n$"
  ${exe} dataset ${work}/missing.db -o ${never} --inputs mixed)
reachdb_expect(pytorch_cli:bad-outputs 2 "^reachdb: --outputs 'delta' is invalid: valid is pose or change\n$"
  ${exe} dataset ${work}/missing.db -o ${never} --outputs delta)
