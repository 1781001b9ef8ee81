# Recorder: the bag writer alone (one second of a full pad per iteration), and mmeloc-recorder
# recording a full pad published by mmeloc-test-recorder-feed (zero loss, CPU cores, peak RSS).
mmeloc_add_benchmark(NAME bench_recorder
  SOURCES bench_recorder.cpp
  LINK mmeloc::recorder_core)
target_compile_definitions(bench_recorder PRIVATE
  MMELOC_RECORDER_BIN="$<TARGET_FILE:mmeloc-recorder>"
  MMELOC_RECORDER_FEED="$<TARGET_FILE:mmeloc-test-recorder-feed>")
add_dependencies(bench_recorder mmeloc-recorder mmeloc-test-recorder-feed)
