# The over-DDS evaluation of a recording: metrics on hand-made outputs, truth and health reports
# with hand-computed values, and the reader on a small recording written here.
mmeloc_add_unit_test(NAME test_evaluate_recording
  SOURCES test_recorded_run.cpp test_recording_reader.cpp
  LINK mmeloc::evaluate_recording mmeloc::recorder_core mmeloc::msgs mmeloc::dds
       mmeloc::test_support
  LABEL unit)
