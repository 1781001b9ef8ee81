# The recorder between processes: mmeloc-test-recorder-feed publishes a synthetic pad, the test
# runs mmeloc-recorder (record / replay / info / export) and checks the recordings it writes.
find_package(SQLite3 REQUIRED)

mmeloc_add_executable(NAME mmeloc-test-recorder-feed
  SOURCES feed_main.cpp
  LINK mmeloc::dds mmeloc::app CLI11::CLI11)

mmeloc_add_unit_test(NAME mmeloc_recorder_integration_tests
  SOURCES test_recorder_processes.cpp test_recorder_split_csv.cpp
  LINK mmeloc::recorder_core mmeloc::msgs SQLite::SQLite3 mmeloc::test_support
  LABEL integration
  TIMEOUT 180)
target_compile_definitions(mmeloc_recorder_integration_tests PRIVATE
  MMELOC_RECORDER_BIN="$<TARGET_FILE:mmeloc-recorder>"
  MMELOC_RECORDER_FEED="$<TARGET_FILE:mmeloc-test-recorder-feed>")
add_dependencies(mmeloc_recorder_integration_tests mmeloc-recorder mmeloc-test-recorder-feed)
