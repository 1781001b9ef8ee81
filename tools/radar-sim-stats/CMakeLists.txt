mmeloc_add_executable(NAME mmeloc-radar-sim-stats SOURCES main.cpp
  LINK mmeloc::app mmeloc::radar_sim mmeloc::radar_core mmeloc::scenario mmeloc::geometry
       mmeloc::config CLI11::CLI11 fmt::fmt)
target_compile_definitions(mmeloc-radar-sim-stats PRIVATE
  MMELOC_SOURCE_CONFIG_DIR="${MMELOC_SOURCE_CONFIG_DIR}")

# Judged by exit codes: a short run of the default scenario succeeds (0); a missing scenario is a
# configuration error (2).
if(MMELOC_BUILD_TESTS)
  add_test(NAME radar_sim_stats_indoor_default
    COMMAND mmeloc-radar-sim-stats --scenario config/scenarios/indoor_default.yaml --seconds 0.05
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME radar_sim_stats_rejects_missing_scenario
    COMMAND sh -c "$<TARGET_FILE:mmeloc-radar-sim-stats> --scenario /nonexistent.yaml; test $? -eq 2"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_property(TEST radar_sim_stats_indoor_default radar_sim_stats_rejects_missing_scenario
               PROPERTY LABELS unit)
endif()
