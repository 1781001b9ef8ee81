# flight-link's MAVLink checked against an independent implementation: the npm package
# node-mavlink, installed into the build tree by a CTest fixture (needs node and npm).
find_program(MMELOC_NODE_EXECUTABLE node)
set(npm_prefix ${PROJECT_BINARY_DIR}/npm-mavlink)

add_test(NAME flight_link.npm_install_node_mavlink
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_npm_mavlink.sh ${npm_prefix})
set_tests_properties(flight_link.npm_install_node_mavlink PROPERTIES
  LABELS unit TIMEOUT 300 FIXTURES_SETUP flight_link_npm)

add_executable(test_flight_link_npm test_npm_crosscheck.cpp)
target_link_libraries(test_flight_link_npm PRIVATE mmeloc::flight_link_core GTest::gtest
                      GTest::gtest_main Threads::Threads)
target_compile_definitions(test_flight_link_npm PRIVATE
  MMELOC_NODE_EXECUTABLE="${MMELOC_NODE_EXECUTABLE}"
  MMELOC_NPM_PREFIX="${npm_prefix}"
  MMELOC_CROSSCHECK_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/mavlink_crosscheck.cjs")
mmeloc_warnings(test_flight_link_npm)
gtest_discover_tests(test_flight_link_npm
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  PROPERTIES LABELS unit TIMEOUT 120 FIXTURES_REQUIRED flight_link_npm
  DISCOVERY_TIMEOUT 60)
