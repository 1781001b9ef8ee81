mmeloc_add_executable(NAME mmeloc-event-info SOURCES main.cpp
  LINK mmeloc::event_codec CLI11::CLI11)
