add_subdirectory(tap)
mmeloc_add_executable(NAME mmeloc-topic-summary SOURCES main.cpp
  LINK mmeloc::app mmeloc::dds mmeloc::topic_tap CLI11::CLI11)
