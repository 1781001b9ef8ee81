mmeloc_add_unit_test(NAME mmeloc_dds_unit_tests
  SOURCES
    test_event_packing.cpp
    test_qos_profiles.cpp
    test_partition.cpp
    test_shutdown_signal.cpp
    test_node_config.cpp
  LINK mmeloc::dds mmeloc::config
  LABEL unit
  TIMEOUT 30)
