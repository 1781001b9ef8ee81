# MAVLink 2 codec (from the specification), the messages flight-link speaks, frame conversions
# and the link logic. Links Eigen and common only.
mmeloc_add_library(NAME flight_link_core
  SOURCES
    src/mavlink.cpp
    src/messages.cpp
    src/frames.cpp
    src/params.cpp
    src/link.cpp
  PUBLIC_LINK Eigen3::Eigen mmeloc::config
  PRIVATE_LINK mmeloc::io)

# The simulated flight controller on the scenario world model (used by the sim-FC program and
# the tests).
mmeloc_add_library(NAME flight_link_sim
  SOURCES src/sim_fc.cpp
  PUBLIC_LINK mmeloc::flight_link_core mmeloc::scenario)
