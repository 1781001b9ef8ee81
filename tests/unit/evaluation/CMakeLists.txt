mmeloc_add_unit_test(NAME test_evaluation
  SOURCES test_metrics.cpp test_trajectory.cpp
  LINK mmeloc::evaluation
  LABEL unit
  TIMEOUT 30)
