mmeloc_add_executable(NAME mmeloc-event-sim-stats SOURCES main.cpp
  LINK mmeloc::event_sim mmeloc::app CLI11::CLI11 fmt::fmt)
target_compile_definitions(mmeloc-event-sim-stats PRIVATE
  MMELOC_SOURCE_CONFIG_DIR="${MMELOC_SOURCE_CONFIG_DIR}")
