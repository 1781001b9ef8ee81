# IDL message types, compiled by fastddsgen at build time into one library, mmeloc::msgs.
# Generated code lives in the build tree only and is compiled without our warning flags; its include
# directory is SYSTEM so that including generated headers does not raise warnings in our own code.

find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

# mmeloc_add_idl_library(NAME <name> IDLS <file.idl>... [HEADERS_DIR <dir>])
# Target `mmeloc_<name>` (alias `mmeloc::<name>`) from the given IDL files. Generated files go to
# <build>/generated/mmeloc/msg and are included as <mmeloc/msg/X.h>, <mmeloc/msg/XPubSubTypes.h>.
# `#include "Y.idl"` lines are read at configure time so that every output also depends on the
# files its IDL includes. One fastddsgen run produces all outputs: fastddsgen also writes the code of
# every included IDL, so one command per IDL would have several rules writing the same files.
function(mmeloc_add_idl_library)
  cmake_parse_arguments(ARG "" "NAME;HEADERS_DIR" "IDLS" ${ARGN})
  set(target mmeloc_${ARG_NAME})
  set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
  set(gen_dir ${gen_root}/mmeloc/msg)
  file(MAKE_DIRECTORY ${gen_dir})

  set(idl_paths "")
  set(outputs "")
  set(sources "")
  foreach(idl ${ARG_IDLS})
    get_filename_component(idl_abs ${idl} ABSOLUTE)
    get_filename_component(stem ${idl} NAME_WE)
    list(APPEND idl_paths ${idl_abs})
    list(APPEND outputs ${gen_dir}/${stem}.h ${gen_dir}/${stem}.cxx
                        ${gen_dir}/${stem}PubSubTypes.h ${gen_dir}/${stem}PubSubTypes.cxx)
    list(APPEND sources ${gen_dir}/${stem}.cxx ${gen_dir}/${stem}PubSubTypes.cxx)
    # Included IDL files must be part of the library too, or their code would be generated unlisted.
    file(STRINGS ${idl_abs} include_lines REGEX "^[ \t]*#[ \t]*include[ \t]+\"[^\"]+\\.idl\"")
    foreach(line ${include_lines})
      string(REGEX REPLACE ".*\"([^\"]+)\\.idl\".*" "\\1" included ${line})
      get_filename_component(included_stem ${included} NAME)
      if(NOT "${ARG_IDLS}" MATCHES "(^|;)${included_stem}\\.idl(;|$)")
        message(FATAL_ERROR "${idl} includes ${included}.idl, which is not in IDLS of ${target}")
      endif()
    endforeach()
  endforeach()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${idl_paths})

  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -I ${CMAKE_CURRENT_SOURCE_DIR} -d ${gen_dir} ${idl_paths}
    DEPENDS ${idl_paths}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    COMMENT "fastddsgen: ${ARG_IDLS}"
    VERBATIM)

  add_library(${target} STATIC ${sources})
  target_include_directories(${target} SYSTEM PUBLIC ${gen_root})
  if(ARG_HEADERS_DIR)
    target_include_directories(${target} PUBLIC ${ARG_HEADERS_DIR})
  endif()
  target_link_libraries(${target} PUBLIC fastcdr fastrtps)
  add_library(mmeloc::${ARG_NAME} ALIAS ${target})
endfunction()

mmeloc_add_idl_library(
  NAME msgs
  HEADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  IDLS
    Header.idl
    EventPacket.idl
    RadarScan.idl
    ImuSample.idl
    DroneMeasurement.idl
    ObjectTrack.idl
    DroneLocation.idl
    GroundTruth.idl
    ServiceHealth.idl)
