mmeloc_add_unit_test(NAME mmeloc_dds_unit_tests
  SOURCES
    test_event_packing.cpp
    test_qos_profiles.cpp
    test_partition.cpp
    test_shutdown_signal.cpp
    test_node_config.cpp
    test_node_cli.cpp
    test_handshake_watch.cpp
  LINK mmeloc::dds mmeloc::app mmeloc::config CLI11::CLI11
  LABEL unit
  TIMEOUT 30)
