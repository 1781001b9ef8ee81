# The tracker node over DDS, fed the simulated sensor streams by a test helper that checks its
# output against the scenario's truth.
mmeloc_add_executable(NAME mmeloc-test-tracker-feed
  SOURCES tracker_feed.cpp
  LINK mmeloc::tracker_eval mmeloc::dds mmeloc::stats CLI11::CLI11 Eigen3::Eigen)

add_test(NAME system.tracker_over_dds
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tracker_over_dds.sh ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.tracker_over_dds PROPERTIES LABELS system TIMEOUT 120)
