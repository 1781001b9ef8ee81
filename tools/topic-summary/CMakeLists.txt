mmeloc_add_executable(NAME mmeloc-topic-summary SOURCES main.cpp
  LINK mmeloc::app mmeloc::dds CLI11::CLI11)
