mmeloc_add_benchmark(NAME bench_tracker_core SOURCES bench_tracker_core.cpp
  LINK mmeloc::tracker_core mmeloc::tracker_eval mmeloc::stats)
# The synthetic propeller/noise generator is shared with the unit tests.
target_include_directories(bench_tracker_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/tracker-core)
