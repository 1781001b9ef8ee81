# EventPacket publishing over DDS shared memory to a subscriber in another process (the same
# binary in --role subscriber): sent / received / lost, latency, CPU. A figure-printing program
# (a timed run between two processes does not fit Google Benchmark's loop).
mmeloc_add_benchmark(NAME bench_event_dds
  SOURCES bench_event_dds.cpp ${PROJECT_SOURCE_DIR}/services/event-driver/node/conversions.cpp
  LINK mmeloc::event_sim mmeloc::dds mmeloc::app mmeloc::stats CLI11::CLI11 spdlog::spdlog
       Threads::Threads)
target_include_directories(bench_event_dds PRIVATE ${PROJECT_SOURCE_DIR}/services/event-driver/node)
