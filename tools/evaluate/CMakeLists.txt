# The evaluation (issue 8): baselines the paper compares mmE-Loc against, run on the same data.
add_subdirectory(core)
add_subdirectory(run)
add_subdirectory(report)
add_subdirectory(recording)

mmeloc_add_executable(NAME mmeloc-evaluate SOURCES main.cpp
  LINK mmeloc::evaluate_report mmeloc::evaluate_recording mmeloc::evaluate_run mmeloc::app CLI11::CLI11 fmt::fmt)
