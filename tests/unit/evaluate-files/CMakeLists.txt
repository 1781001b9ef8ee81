# The file-based evaluation: the IMU CSV and TUM readers on hand-written texts, bad input errors,
# and a round trip through files the simulator writes at test time (EVT 3.0 RAW, UART TLV, CSV,
# TUM; a few tens of MB under the build tree, never committed) against what was written.
mmeloc_add_unit_test(NAME test_evaluate_files
  SOURCES test_file_inputs.cpp test_files_round_trip.cpp
  LINK mmeloc::evaluate_files mmeloc::evaluate_run mmeloc::tracker_eval mmeloc::scenario
       mmeloc::test_support
       mmeloc::event_codec mmeloc::radar_core
  LABEL unit
  TIMEOUT 120)
target_compile_definitions(test_evaluate_files PRIVATE
  MMELOC_EVALUATE_TOOL="$<TARGET_FILE:mmeloc-evaluate>")
add_dependencies(test_evaluate_files mmeloc-evaluate)
