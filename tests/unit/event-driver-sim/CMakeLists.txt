# The simulated event camera: the per-pixel model, geometry, parameters, realism against the
# paper's figures, determinism, occlusion, illumination, EVT 3.0 round trip.
find_library(MMELOC_OPENCV_IMGPROC_LIB NAMES opencv_imgproc REQUIRED)
mmeloc_add_unit_test(NAME test_event_sim
  SOURCES
    test_pixel.cpp
    test_geometry.cpp
    test_params.cpp
    test_camera.cpp
    test_rain.cpp
  LINK mmeloc::event_sim ${MMELOC_OPENCV_IMGPROC_LIB} ${MMELOC_OPENCV_CORE_LIB}
  TIMEOUT 120)
target_include_directories(test_event_sim SYSTEM PRIVATE ${MMELOC_OPENCV_INCLUDE_DIR})

# The statistics tool, judged by its exit code.
add_test(NAME EventSimStatsCli.GivenIndoorDefaultWhenRunThenExitsZero
  COMMAND mmeloc-event-sim-stats --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/indoor_default.yaml
          --seconds 0.05 --start 12)
add_test(NAME EventSimStatsCli.GivenMissingScenarioWhenRunThenExitsTwo
  COMMAND sh -c "\"$0\" --scenario /nonexistent.yaml; test $? -eq 2"
          $<TARGET_FILE:mmeloc-event-sim-stats>)
set_tests_properties(EventSimStatsCli.GivenIndoorDefaultWhenRunThenExitsZero
                     EventSimStatsCli.GivenMissingScenarioWhenRunThenExitsTwo
  PROPERTIES LABELS unit TIMEOUT 60)
