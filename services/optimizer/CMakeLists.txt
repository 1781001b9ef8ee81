# Optimizer service: GAJO (paper §4.2, §5.1). core/ is the DDS-free library; node/ (DDS wiring and
# main) is added when it exists.
add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
