# Evaluation metrics shared by the evaluation tool and the recorder's exports: trajectories and the
# TUM format, time alignment to ground truth by stamp, error statistics, the results' JSON names.
find_package(nlohmann_json 3 REQUIRED)
mmeloc_add_library(NAME evaluation
  SOURCES src/trajectory.cpp src/metrics.cpp src/json.cpp
  PUBLIC_LINK Eigen3::Eigen nlohmann_json::nlohmann_json)
