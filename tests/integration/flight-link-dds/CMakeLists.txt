# mmeloc-flight-link alone on DDS against the simulated flight controller: IMU from the scenario
# out on DDS, DroneLocation in as LANDING_TARGET checked by the simulated FC, link loss in health.
mmeloc_add_unit_test(NAME test_flight_link_dds
  SOURCES test_flight_link_dds.cpp test_flight_link_serial.cpp
  LINK mmeloc::dds mmeloc::scenario mmeloc::flight_link_core util
  LABEL integration
  TIMEOUT 120)
target_include_directories(test_flight_link_dds PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration/dds)
target_compile_definitions(test_flight_link_dds PRIVATE
  MMELOC_FLIGHT_LINK="$<TARGET_FILE:mmeloc-flight-link>"
  MMELOC_FLIGHT_LINK_SIM_FC="$<TARGET_FILE:mmeloc-flight-link-sim-fc>")
add_dependencies(test_flight_link_dds mmeloc-flight-link mmeloc-flight-link-sim-fc)
