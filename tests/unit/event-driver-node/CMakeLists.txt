# The event-driver node's DDS-free parts (compiled here from the node's sources).
mmeloc_add_unit_test(NAME test_event_driver_node_parts
  SOURCES test_issue_log.cpp ${PROJECT_SOURCE_DIR}/services/event-driver/node/issue_log.cpp
  LINK mmeloc::event_codec
  LABEL unit)
target_include_directories(test_event_driver_node_parts PRIVATE
  ${PROJECT_SOURCE_DIR}/services/event-driver/node)
