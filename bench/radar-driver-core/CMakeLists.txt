mmeloc_add_benchmark(NAME bench_radar_driver_core SOURCES bench_radar_core.cpp
  LINK mmeloc::radar_core mmeloc::geometry)
