# The file-based evaluation (DDS-free): readers of a pad's files (events through the event
# driver's FileSource and slicer, radar through the radar driver's UART parser or DCA1000 chain,
# IMU CSV, TUM ground truth) and run_files(), the methods of evaluate_run's engine on them.
mmeloc_add_library(NAME evaluate_files
  SOURCES src/file_inputs.cpp src/run_files.cpp
  PUBLIC_LINK mmeloc::evaluate_run mmeloc::evaluation mmeloc::event_codec mmeloc::radar_core
              mmeloc::optimizer_core
  PRIVATE_LINK mmeloc::event_sim mmeloc::radar_sim mmeloc::scenario mmeloc::geometry
               mmeloc::stats)
