# The real mmeloc-event-driver binary on generated recordings, judged over DDS (health counters,
# event packets) and by its exit code. The child-process helper is the DDS integration tests'.
mmeloc_add_unit_test(NAME test_event_driver_node
  SOURCES test_decode_issues_health.cpp
  LINK mmeloc::dds mmeloc::event_codec
  LABEL integration
  TIMEOUT 120)
target_include_directories(test_event_driver_node PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration/dds)
target_compile_definitions(test_event_driver_node PRIVATE
  MMELOC_EVENT_DRIVER="$<TARGET_FILE:mmeloc-event-driver>")
add_dependencies(test_event_driver_node mmeloc-event-driver)
