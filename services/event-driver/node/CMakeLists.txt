mmeloc_add_executable(NAME mmeloc-event-driver
  SOURCES main.cpp conversions.cpp issue_log.cpp
  LINK mmeloc::event_sim mmeloc::event_codec mmeloc::app mmeloc::dds mmeloc::scenario
       mmeloc::geometry CLI11::CLI11 spdlog::spdlog)
target_include_directories(mmeloc-event-driver PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
