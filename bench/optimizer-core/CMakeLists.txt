find_package(Ceres REQUIRED)
mmeloc_add_benchmark(NAME bench_optimizer_core
  SOURCES bench_gajo.cpp
  LINK mmeloc::optimizer_core mmeloc::stats Ceres::ceres)
