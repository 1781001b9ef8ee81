mmeloc_add_benchmark(NAME bench_radar_driver_sim SOURCES bench_radar_sim.cpp
  LINK mmeloc::radar_sim mmeloc::radar_core mmeloc::scenario mmeloc::geometry)
