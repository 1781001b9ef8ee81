find_package(SQLite3 REQUIRED)
mmeloc_add_unit_test(NAME test_recorder_core
  SOURCES test_bag.cpp test_split_writer.cpp test_formats.cpp test_record_pipeline.cpp test_recording.cpp
  LINK mmeloc::recorder_core SQLite::SQLite3 mmeloc::test_support
  LABEL unit
  TIMEOUT 120)
