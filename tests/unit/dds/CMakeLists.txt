mmeloc_add_unit_test(NAME mmeloc_dds_unit_tests
  SOURCES
    test_event_packing.cpp
    test_qos_profiles.cpp
    test_partition.cpp
    test_shutdown_signal.cpp
  LINK mmeloc::dds
  LABEL unit
  TIMEOUT 30)
