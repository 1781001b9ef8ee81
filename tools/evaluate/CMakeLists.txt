# The evaluation: baselines the paper compares mmE-Loc against, run on the same data,
# three ways: in one process on the simulator (run), on a pad's files (files), and on the
# recording of a real-time run over DDS (recording).
add_subdirectory(core)
add_subdirectory(run)
add_subdirectory(files)
add_subdirectory(report)
add_subdirectory(recording)

mmeloc_add_executable(NAME mmeloc-evaluate SOURCES main.cpp
  LINK mmeloc::evaluate_report mmeloc::evaluate_files mmeloc::evaluate_recording
       mmeloc::evaluate_run mmeloc::app CLI11::CLI11 fmt::fmt)
