# The simulated event camera (the event-driver's default source) and its label statistics:
# DDS-free, on the scenario world model and the pad calibration. Kept apart from the decoding
# core, which must stay standard-library only for the fuzz build.

# OpenCV ships no CMake package config here: find its core library and headers directly
# (cv::dft for the event-count spectra of the label statistics).
find_library(MMELOC_OPENCV_CORE_LIB NAMES opencv_core REQUIRED)
find_path(MMELOC_OPENCV_INCLUDE_DIR NAMES opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)

mmeloc_add_library(NAME event_sim
  SOURCES
    src/sim_analysis.cpp
    src/sim_camera.cpp
    src/sim_geometry.cpp
    src/sim_params.cpp
    src/sim_pixel.cpp
    src/sim_rain.cpp
  PUBLIC_LINK mmeloc::event_codec mmeloc::scenario mmeloc::geometry mmeloc::config Eigen3::Eigen
  PRIVATE_LINK ${MMELOC_OPENCV_CORE_LIB})
target_include_directories(mmeloc_event_sim SYSTEM PRIVATE ${MMELOC_OPENCV_INCLUDE_DIR})
