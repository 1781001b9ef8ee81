mmeloc_add_unit_test(NAME test_radar_driver_sim
  SOURCES
    test_sim_point_targets.cpp
    test_sim_scenario.cpp
    test_sim_config.cpp
  LINK mmeloc::radar_sim mmeloc::radar_core mmeloc::scenario mmeloc::geometry mmeloc::config
  LABEL unit
  TIMEOUT 120)
