# The scenario world model every simulated sensor draws from (drone models, trajectories, scene,
# distractors, IMU), read from config/scenarios/*.yaml.
mmeloc_add_library(NAME scenario
  SOURCES
    src/attitude.cpp
    src/distractors.cpp
    src/drone_model.cpp
    src/imu.cpp
    src/scenario_config.cpp
    src/scene.cpp
    src/smooth_wave.cpp
    src/trajectory.cpp
    src/world.cpp
  PUBLIC_LINK Eigen3::Eigen mmeloc::config
  PRIVATE_LINK fmt::fmt)
