# Recorder service: core/ (DDS-free: SQLite bag, split and disk budget, gap accounting, MCAP, CSV and
# TUM export) + node/ (mmeloc-recorder: record / info / replay / export over DDS).
add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
