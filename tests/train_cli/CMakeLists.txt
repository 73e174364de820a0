# `reachdb train` and `reachdb eval`, the real binary on real library files:
# model written and registered, resume after --stop-after-epochs or SIGINT
# gives the same bytes, eval beats the mean-motion baseline and stores its
# summary, and one-line errors for bad input.
find_program(SQLITE3_SHELL sqlite3 REQUIRED)
# Debian's python (the pyenv one first on PATH may lack nothing here, but
# the suite uses the system interpreter throughout).
find_program(SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
set(exe $<TARGET_FILE:reachdb>)
set(work ${CMAKE_CURRENT_BINARY_DIR}/out)

foreach(mode train signal eval bad-data)
  add_test(NAME train_cli:${mode}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/train_cli_test.sh ${mode} ${exe} ${SQLITE3_SHELL}
            ${SYSTEM_PYTHON3} ${work}/${mode})
  set_tests_properties(train_cli:${mode} PROPERTIES TIMEOUT 600)
endforeach()

# reachdb_train_error(<name> <regex> <args...>): exit 2 and one line naming the value.
function(reachdb_train_error name regex)
  reachdb_expect(train_cli:${name} 2 "${regex}" ${exe} ${ARGN})
endfunction()
set(never ${work}/never)
# A missing library is the file system refusing (ErrorKind::kIo): exit 3.
reachdb_expect(train_cli:missing-library 3 "^reachdb: library '.*missing.db' does not exist\n$" ${exe}
  train ${work}/missing.db -o ${never}.rdbn)
reachdb_train_error(epochs-0 "^reachdb: --epochs 0 is invalid: valid is at least 1\n$"
  train ${work}/missing.db -o ${never}.rdbn --epochs 0)
reachdb_train_error(bad-optimizer "^reachdb: --optimizer: optimizer 'rmsprop' is unknown: valid are sgd, momentum, adam\n$"
  train ${work}/missing.db -o ${never}.rdbn --optimizer rmsprop)
reachdb_train_error(bad-schedule "^reachdb: --schedule: learning-rate schedule 'linear' is unknown: valid are constant, step, cosine\n$"
  train ${work}/missing.db -o ${never}.rdbn --schedule linear)
reachdb_train_error(bad-hidden "^reachdb: --hidden '64,x' is invalid: valid is comma-separated widths 1 to 65536, e.g. 800,600\n$"
  train ${work}/missing.db -o ${never}.rdbn --hidden 64,x)
reachdb_train_error(bad-rate "^reachdb: --learning-rate: -1 is invalid: valid is a positive finite number\n$"
  train ${work}/missing.db -o ${never}.rdbn --learning-rate=-1)
# NaN is the default's sentinel: given, it is refused, not taken as the default.
reachdb_train_error(nan-rate "^reachdb: --learning-rate: nan is invalid: valid is a positive finite number\n$"
  train ${work}/missing.db -o ${never}.rdbn --learning-rate nan)
reachdb_train_error(seed-overflow "^reachdb: --seed: 99999999999999999999 is invalid: valid is 0 to 9223372036854775807\n$"
  train ${work}/missing.db -o ${never}.rdbn --seed 99999999999999999999)
reachdb_train_error(eval-limit-overflow "^reachdb: --limit: 99999999999999999999 is invalid: valid is 0 to 9223372036854775807\n$"
  eval ${work}/missing.db --model ${never}.rdbn --limit 99999999999999999999)
reachdb_train_error(bad-dropout "^reachdb: --dropout 1 is invalid: valid is 0 to below 1\n$"
  train ${work}/missing.db -o ${never}.rdbn --dropout 1)
reachdb_train_error(bad-outputs "^reachdb: --outputs 'delta' is invalid: valid is pose or change\n$"
  train ${work}/missing.db -o ${never}.rdbn --outputs delta)
reachdb_train_error(bad-goal-input "^reachdb: --goal-input 'hand' is invalid: valid is world or palm\n$"
  train ${work}/missing.db -o ${never}.rdbn --goal-input hand)
reachdb_train_error(bad-hand-loss "^reachdb: --hand-loss '1,-2' is invalid: valid is POSITION,ROTATION weights >= 0, e.g. 1,1 \\(0,0: the pose MSE alone\\)\n$"
  train ${work}/missing.db -o ${never}.rdbn --hand-loss=1,-2)
reachdb_train_error(hand-loss-one-weight "^reachdb: --hand-loss '1' is invalid: valid is POSITION,ROTATION weights >= 0, e.g. 1,1 \\(0,0: the pose MSE alone\\)\n$"
  train ${work}/missing.db -o ${never}.rdbn --hand-loss 1)
reachdb_train_error(bad-weights "^reachdb: --weights 'half' is invalid: valid is float32 or float16\n$"
  train ${work}/missing.db -o ${never}.rdbn --weights half)
reachdb_train_error(bad-hand-loss-from "^reachdb: --hand-loss-from 'legs' is invalid: valid is root, pelvis or spine\n$"
  train ${work}/missing.db -o ${never}.rdbn --hand-loss 1,1 --hand-loss-from legs)
reachdb_train_error(bad-hand-loss-networks "^reachdb: --hand-loss-networks 11 is invalid: valid is 1 to 10 \\(the last networks of the chain\\)\n$"
  train ${work}/missing.db -o ${never}.rdbn --hand-loss 1,1 --hand-loss-networks 11)
reachdb_train_error(unwritable-output "^reachdb: -o '/nonexistent/m.rdbn' cannot be written: folder '/nonexistent' does not exist or is not writable\n$"
  train ${work}/missing.db -o /nonexistent/m.rdbn)
# A missing file is the file system refusing (ErrorKind::kIo): exit 3.
reachdb_expect(train_cli:eval-missing-model 3
  "^reachdb: cannot open .*missing.rdbn.*: no such file or not readable\n$" ${exe}
  eval ${work}/missing.db --model ${work}/missing.rdbn)
