# mmeloc-launch: the airport description and compose generation (GoogleTest), and the supervisor
# run on small shell programs that crash, finish, or wait for SIGTERM (judged by exit codes).
mmeloc_add_unit_test(NAME test_launcher_airport
  SOURCES test_airport.cpp
  LINK mmeloc::launcher mmeloc::config yaml-cpp
  LABEL integration)

add_test(NAME integration.launcher_supervision
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launcher_supervision.sh
          $<TARGET_FILE:mmeloc-launch> ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(integration.launcher_supervision PROPERTIES LABELS integration TIMEOUT 120)
