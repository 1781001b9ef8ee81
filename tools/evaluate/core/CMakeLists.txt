# DDS-free baselines (paper §6): EKF fusion, radar-only clustering + Kalman filter (mDrone-like),
# monocular depth from the box size (EventDodge-S-like).
mmeloc_add_library(NAME evaluate_core
  SOURCES src/kalman.cpp src/ekf_fusion.cpp src/monocular_depth.cpp src/radar_cluster_tracker.cpp
  PUBLIC_LINK Eigen3::Eigen mmeloc::geometry mmeloc::optimizer_core)
