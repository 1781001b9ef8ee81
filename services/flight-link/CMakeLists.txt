# flight-link service: MAVLink 2 to the drone's flight controller. core/ is the DDS-free library
# (codec, messages, frames, the link logic, the simulated FC); node/ holds the DDS node and the
# simulated flight controller program.
add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
