# The optimizer node over DDS, fed synthetic measurements by a test helper that checks its output.
mmeloc_add_executable(NAME mmeloc-test-measurement-feed
  SOURCES measurement_feed.cpp
  LINK mmeloc::dds mmeloc::stats CLI11::CLI11 Eigen3::Eigen)

add_test(NAME system.optimizer_over_dds
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/optimizer_over_dds.sh ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.optimizer_over_dds PROPERTIES LABELS system TIMEOUT 90)
