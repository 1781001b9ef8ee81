# The tracker node over DDS, fed the simulated sensor streams by a test helper that checks its
# output against the scenario's truth.
mmeloc_add_executable(NAME mmeloc-test-tracker-feed
  SOURCES tracker_feed.cpp
  LINK mmeloc::tracker_eval mmeloc::dds mmeloc::stats CLI11::CLI11 Eigen3::Eigen)

add_test(NAME system.tracker_over_dds
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tracker_over_dds.sh ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.tracker_over_dds PROPERTIES LABELS system TIMEOUT 120)

# The same over 2.5 s with every radar scan published 1.5 s before the slices of its time (the
# camera's path behind the radar's, as measured over DDS with the simulated pad on 2 cores): the
# tracker puts them back in time order, so it keeps tracking with a current radar observation and
# never goes radar-only. Taken as they came (input.radar_hold_ms: 0), the scans of a slice's time
# had left the tracker's 1 s history before the slice arrived: 41 % of slices measured, not 81 %.
add_test(NAME system.tracker_over_dds_radar_ahead
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tracker_over_dds.sh ${PROJECT_BINARY_DIR}
          --seconds 2.5 --tolerance-px 3 --min-fraction 0.7 --radar-lead-ms 1500
          --min-radar-fraction 0.9
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.tracker_over_dds_radar_ahead PROPERTIES LABELS system TIMEOUT 120)
