# The MCAP export read back by the official MCAP reader from the npm registry, installed into the
# build tree by a CTest fixture (fails clearly when node / npm are missing).
add_test(NAME system.recorder_npm_setup
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/npm_setup.sh ${PROJECT_BINARY_DIR}/npm)
set_tests_properties(system.recorder_npm_setup PROPERTIES
  LABELS system TIMEOUT 600 FIXTURES_SETUP recorder_npm)

add_test(NAME system.recorder_mcap_read_by_mcap_core
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap_check.sh ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.recorder_mcap_read_by_mcap_core PROPERTIES
  LABELS system TIMEOUT 180 FIXTURES_REQUIRED recorder_npm)
