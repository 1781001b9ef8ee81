# DDS-free baselines (paper §6): EKF fusion, radar-only clustering + Kalman filter (mDrone-like),
# monocular depth from the box size (EventDodge-S-like), stereo triangulation of two cameras' box
# centres (EventDodge-D-like); and the detection-free front end of the ablation "GAJO without CCT"
# (paper §5.4), which takes the event and radar driver types.
mmeloc_add_library(NAME evaluate_core
  SOURCES src/kalman.cpp src/ekf_fusion.cpp src/monocular_depth.cpp src/radar_cluster_tracker.cpp
          src/naive_front_end.cpp src/stereo_triangulation.cpp
  PUBLIC_LINK Eigen3::Eigen mmeloc::geometry mmeloc::optimizer_core mmeloc::event_codec
              mmeloc::radar_core)
