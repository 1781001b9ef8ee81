# The over-DDS way of the evaluation: a recording of a real-time run (mmeloc-recorder) scored
# against its recorded ground truth, with latency per stage and resources per service.
# recorded_run is DDS-free; recording_reader decodes the recorded samples.
mmeloc_add_library(NAME evaluate_recording
  SOURCES src/recorded_run.cpp src/recording_reader.cpp
  PUBLIC_LINK mmeloc::evaluate_run mmeloc::evaluation
  PRIVATE_LINK mmeloc::recorder_core mmeloc::dds mmeloc::msgs fmt::fmt)
