# Event-camera driver: a DDS-free decoding core, and the DDS node once it exists.
add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
