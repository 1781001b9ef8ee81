mmeloc_add_executable(NAME mmeloc-world-sim
  SOURCES main.cpp world_sim_params.cpp conversions.cpp
  LINK mmeloc::app mmeloc::dds mmeloc::scenario CLI11::CLI11 spdlog::spdlog)
target_include_directories(mmeloc-world-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
