mmeloc_add_executable(NAME mmeloc-scenario-info SOURCES main.cpp
  LINK mmeloc::app mmeloc::scenario CLI11::CLI11 fmt::fmt)
