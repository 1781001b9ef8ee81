# mmeloc-launch: the airport description (pads, services, discovery, statistics, restarts), the
# native supervisor and the docker-compose generator. The library is DDS-free.
mmeloc_add_library(NAME launcher
  SOURCES src/airport.cpp src/compose.cpp src/supervisor.cpp
  PRIVATE_LINK mmeloc::config mmeloc::app)
mmeloc_add_executable(NAME mmeloc-launch SOURCES main.cpp
  LINK mmeloc::launcher mmeloc::app CLI11::CLI11)
