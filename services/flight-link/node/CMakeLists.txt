mmeloc_add_executable(NAME mmeloc-flight-link
  SOURCES main.cpp conversions.cpp transport.cpp
  LINK mmeloc::flight_link_core mmeloc::app mmeloc::dds mmeloc::stats mmeloc::io CLI11::CLI11
       spdlog::spdlog)
target_include_directories(mmeloc-flight-link PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The simulated flight controller: no DDS, MAVLink over UDP only.
mmeloc_add_executable(NAME mmeloc-flight-link-sim-fc
  SOURCES sim_fc_main.cpp transport.cpp
  LINK mmeloc::flight_link_sim mmeloc::app mmeloc::dds mmeloc::io CLI11::CLI11 spdlog::spdlog)
target_include_directories(mmeloc-flight-link-sim-fc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
