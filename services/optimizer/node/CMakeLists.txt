mmeloc_add_executable(NAME mmeloc-optimizer
  SOURCES main.cpp conversions.cpp
  LINK mmeloc::optimizer_core mmeloc::app mmeloc::dds mmeloc::geometry CLI11::CLI11 spdlog::spdlog)
target_include_directories(mmeloc-optimizer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
