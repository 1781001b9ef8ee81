# DDS between processes: the test process reads, mmeloc-dds-probe publishes.
mmeloc_add_executable(NAME mmeloc-dds-probe
  SOURCES probe_main.cpp
  LINK mmeloc::dds CLI11::CLI11 spdlog::spdlog)

mmeloc_add_unit_test(NAME mmeloc_dds_integration_tests
  SOURCES test_dds_cross_process.cpp test_participant.cpp
  LINK mmeloc::dds
  LABEL integration
  TIMEOUT 60)
target_compile_definitions(mmeloc_dds_integration_tests PRIVATE
  MMELOC_DDS_PROBE="$<TARGET_FILE:mmeloc-dds-probe>")
add_dependencies(mmeloc_dds_integration_tests mmeloc-dds-probe)
