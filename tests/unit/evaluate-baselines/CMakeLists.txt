mmeloc_add_unit_test(NAME test_evaluate_baselines
  SOURCES test_kalman.cpp test_ekf_fusion.cpp test_monocular_depth.cpp test_radar_cluster_tracker.cpp
          test_naive_front_end.cpp test_stereo_triangulation.cpp
  LINK mmeloc::evaluate_core mmeloc::test_support
  LABEL unit
  TIMEOUT 60)
