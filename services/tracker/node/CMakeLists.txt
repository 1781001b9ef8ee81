mmeloc_add_executable(NAME mmeloc-tracker
  SOURCES main.cpp conversions.cpp
  LINK mmeloc::tracker_core mmeloc::app mmeloc::dds mmeloc::geometry CLI11::CLI11 spdlog::spdlog)
target_include_directories(mmeloc-tracker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
