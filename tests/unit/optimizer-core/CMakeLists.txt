find_package(Ceres REQUIRED)
mmeloc_add_unit_test(NAME test_optimizer_core
  SOURCES test_params.cpp test_factors.cpp test_imu.cpp test_incremental.cpp test_gajo.cpp
    test_prediction_timer.cpp
  LINK mmeloc::optimizer_core Ceres::ceres
  LABEL unit
  TIMEOUT 300)
