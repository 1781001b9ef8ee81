mmeloc_add_unit_test(NAME test_scenario
  SOURCES
    test_attitude.cpp
    test_config.cpp
    test_distractors.cpp
    test_drone_model.cpp
    test_imu.cpp
    test_trajectory.cpp
    test_world.cpp
  LINK mmeloc::scenario mmeloc::config)

# The CLI, judged by exit codes: 0 on a shipped file, 2 (configuration error) on a bad one.
add_test(NAME ScenarioInfoCli.GivenShippedDefaultWhenDescribedThenExitsZero
  COMMAND mmeloc-scenario-info --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/indoor_default.yaml
          --seed 3)
add_test(NAME ScenarioInfoCli.GivenUnknownDroneModelWhenDescribedThenExitsTwo
  COMMAND sh -c "\"$0\" --scenario \"$1\"; test $? -eq 2"
          $<TARGET_FILE:mmeloc-scenario-info>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_unknown_model.yaml)
set_tests_properties(ScenarioInfoCli.GivenShippedDefaultWhenDescribedThenExitsZero
                     ScenarioInfoCli.GivenUnknownDroneModelWhenDescribedThenExitsTwo
  PROPERTIES LABELS unit TIMEOUT 30)
