mmeloc_add_unit_test(NAME test_geometry SOURCES test_camera.cpp test_direction.cpp test_calibration.cpp
  LINK mmeloc::geometry)
