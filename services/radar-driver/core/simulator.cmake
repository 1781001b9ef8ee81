# The raw-signal radar simulator: IF samples synthesised from the scenario world, for the radar
# driver's `source: sim` (DDS-free, like the rest of the core). A library of its own so that the
# real-sensor core does not depend on the scenario model.
mmeloc_add_library(NAME radar_sim
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/src/sim_params.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/driver_config.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/sim_radar.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/sim_synth.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/sim_truth.cpp
    ${CMAKE_CURRENT_LIST_DIR}/src/sim_source.cpp
  PUBLIC_LINK mmeloc::radar_core mmeloc::scenario mmeloc::geometry Eigen3::Eigen
  PRIVATE_LINK mmeloc::config mmeloc::io)
# The synthesis kernel is a few multiply-adds per sample and scatterer: let the compiler fuse
# them (the ISO default forbids contraction) for the wide versions the kernel is cloned into.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/src/sim_synth.cpp
  PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
