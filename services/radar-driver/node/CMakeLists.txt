mmeloc_add_executable(NAME mmeloc-radar-driver
  SOURCES main.cpp conversions.cpp
  LINK mmeloc::radar_sim mmeloc::radar_core mmeloc::app mmeloc::dds mmeloc::scenario
       mmeloc::geometry CLI11::CLI11 spdlog::spdlog)
target_include_directories(mmeloc-radar-driver PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
