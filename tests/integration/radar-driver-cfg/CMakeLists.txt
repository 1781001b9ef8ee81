# The radar driver node's start-up over a pseudo-terminal playing the sensor's CLI port.
if(TARGET mmeloc-radar-driver)
  mmeloc_add_unit_test(NAME test_radar_driver_cfg_startup SOURCES test_cfg_startup.cpp
    LINK mmeloc::test_support LABEL integration TIMEOUT 60)
  add_dependencies(test_radar_driver_cfg_startup mmeloc-radar-driver)
  target_compile_definitions(test_radar_driver_cfg_startup PRIVATE
    RADAR_DRIVER_EXE="$<TARGET_FILE:mmeloc-radar-driver>")
endif()
