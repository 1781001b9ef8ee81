# Decoding core: standard library only, so the fuzz targets can compile these sources with clang
# and sanitizers on their own (tests/fuzz/event-codec lists the same files).
set(MMELOC_EVENT_CODEC_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/dat_decoder.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/decode_counters.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/event_stats.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/evt_encoders.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/file_source.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/raw_header.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/text_decoder.cpp
  CACHE INTERNAL "Sources of mmeloc_event_codec")
set(MMELOC_EVENT_CODEC_HEADERS
  ${CMAKE_CURRENT_SOURCE_DIR}/include/mmeloc/event_driver/dat_decoder.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/mmeloc/event_driver/decode_counters.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/mmeloc/event_driver/decoder_options.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/mmeloc/event_driver/event.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/mmeloc/event_driver/event_slicer.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/mmeloc/event_driver/event_stats.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/mmeloc/event_driver/evt2_decoder.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/mmeloc/event_driver/evt3_decoder.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/mmeloc/event_driver/evt_encoders.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/mmeloc/event_driver/file_source.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/mmeloc/event_driver/raw_header.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/mmeloc/event_driver/text_decoder.hpp
  CACHE INTERNAL "Public headers of mmeloc_event_codec")
set(MMELOC_EVENT_CODEC_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  CACHE INTERNAL "Public headers of mmeloc_event_codec")
mmeloc_add_library(NAME event_codec SOURCES ${MMELOC_EVENT_CODEC_SOURCES})
add_subdirectory(sim)
