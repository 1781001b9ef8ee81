# The evaluation (issue 8): baselines the paper compares mmE-Loc against, run on the same data.
add_subdirectory(core)
