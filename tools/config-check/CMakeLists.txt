mmeloc_add_executable(NAME mmeloc-config-check SOURCES main.cpp
  LINK mmeloc::app mmeloc::geometry CLI11::CLI11)
