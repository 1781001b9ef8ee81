# Recorder core: links SQLite and common only, no DDS.
find_package(SQLite3 REQUIRED)

mmeloc_add_library(NAME recorder_core
  SOURCES
    src/bag.cpp
    src/split_writer.cpp
    src/recording.cpp
    src/record_pipeline.cpp
    src/gap_tracker.cpp
    src/cdr_header.cpp
    src/mcap_writer.cpp
    src/trajectory.cpp
    src/params.cpp
  PUBLIC_LINK mmeloc::config
  PRIVATE_LINK SQLite::SQLite3 spdlog::spdlog)
