# CCT evaluation against the simulators' labels: a DDS-free library (shared by the tool and the
# tests) and the mmeloc-tracker-eval command line.
mmeloc_add_library(NAME tracker_eval
  SOURCES src/evaluation.cpp
  PUBLIC_LINK mmeloc::tracker_core
  PRIVATE_LINK mmeloc::event_sim mmeloc::radar_sim mmeloc::radar_core mmeloc::scenario
               mmeloc::geometry mmeloc::config fmt::fmt)

mmeloc_add_executable(NAME mmeloc-tracker-eval SOURCES main.cpp
  LINK mmeloc::tracker_eval mmeloc::app CLI11::CLI11)
target_compile_definitions(mmeloc-tracker-eval PRIVATE MMELOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Judged by exit codes: a short run succeeds (0); a missing scenario is a configuration error (2).
if(MMELOC_BUILD_TESTS)
  add_test(NAME tracker_eval_indoor_default
    COMMAND mmeloc-tracker-eval --scenario indoor_default --seconds 0.2
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME tracker_eval_rejects_missing_scenario
    COMMAND sh -c "$<TARGET_FILE:mmeloc-tracker-eval> --scenario /nonexistent.yaml; test $? -eq 2"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_property(TEST tracker_eval_indoor_default tracker_eval_rejects_missing_scenario
               PROPERTY LABELS unit)
endif()
