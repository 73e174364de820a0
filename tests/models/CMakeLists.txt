# The shipped model (models/reach-chain.rdbn): it loads as the default of
# synth and sweep, and its hand errors on a fixed grid of requests, before
# and after the IK post-processing, match the figures recorded when it was
# made (models/shipped-figures.json), so a changed chain, model file reader
# or post-processing cannot degrade it silently.
set(script ${CMAKE_CURRENT_SOURCE_DIR}/shipped_model_test.sh)
add_test(NAME models:shipped-figures
  COMMAND sh ${script} $<TARGET_FILE:reachdb> /usr/bin/python3
          ${PROJECT_SOURCE_DIR}/models ${CMAKE_CURRENT_BINARY_DIR}/out)
set_tests_properties(models:shipped-figures PROPERTIES TIMEOUT 300)
