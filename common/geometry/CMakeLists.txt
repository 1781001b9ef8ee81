mmeloc_add_library(NAME geometry
  SOURCES src/camera.cpp src/direction.cpp src/calibration.cpp
  PUBLIC_LINK Eigen3::Eigen mmeloc::config)
