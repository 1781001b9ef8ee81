# The radar driver's DDS-free core: TI UART TLV parser and writer, .cfg parser and sender, serial
# port, DCA1000 reader and the host-side FMCW chain. FFTs come from FFTW3 (single precision).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)

mmeloc_add_library(NAME radar_core
  SOURCES
    src/uart_tlv_parser.cpp
    src/uart_tlv_writer.cpp
    src/chirp_config.cpp
    src/cfg_sender.cpp
    src/serial_port.cpp
    src/dca1000_reader.cpp
    src/dca1000_source.cpp
    src/fmcw_processor.cpp
    src/processing_params.cpp
  PUBLIC_LINK mmeloc::geometry Eigen3::Eigen
  PRIVATE_LINK mmeloc::config mmeloc::io PkgConfig::FFTW3F)

# Sources the standalone byte parsers need (standard library only): the fuzz targets compile
# these directly with clang.
set(MMELOC_RADAR_PARSER_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/uart_tlv_parser.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/uart_tlv_writer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/chirp_config.cpp
  CACHE INTERNAL "radar parser sources (standard library only)")
set(MMELOC_RADAR_CORE_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  CACHE INTERNAL "radar core public headers")

# The raw-signal simulator (simulator.cmake, when present) adds its own sources to the core.
include(${CMAKE_CURRENT_SOURCE_DIR}/simulator.cmake OPTIONAL)
