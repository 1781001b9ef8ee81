# GAJO core: factors, short-term tracking, incremental window solver, motion-aware trigger, and a
# Ceres reference solver for the same window. Links Eigen, Ceres and common only.
find_package(Ceres REQUIRED)

mmeloc_add_library(NAME optimizer_core
  SOURCES
    src/types.cpp
    src/params.cpp
    src/factors.cpp
    src/incremental_solver.cpp
    src/short_term.cpp
    src/imu.cpp
    src/gajo.cpp
    src/prediction_timer.cpp
    src/ceres_window.cpp
  PUBLIC_LINK Eigen3::Eigen mmeloc::geometry mmeloc::config mmeloc::stats
  PRIVATE_LINK Ceres::ceres)
