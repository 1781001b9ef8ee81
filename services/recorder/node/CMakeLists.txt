# mmeloc-recorder: record / info / replay / export. The IDL text of every topic type is compiled
# into the binary (a recording and an MCAP export carry it), read from idl/ at configure time.
set(idl_dir ${PROJECT_SOURCE_DIR}/idl)
set(idl_stems Header EventPacket RadarScan ImuSample DroneMeasurement ObjectTrack DroneLocation
              GroundTruth ServiceHealth)
set(idl_cases "")
foreach(stem ${idl_stems})
  file(READ ${idl_dir}/${stem}.idl text)
  string(APPEND idl_cases "  if (stem == \"${stem}\") return R\"mmeloc_idl(${text})mmeloc_idl\";\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${idl_dir}/${stem}.idl)
endforeach()
set(idl_source ${CMAKE_CURRENT_BINARY_DIR}/idl_texts.cpp)
file(CONFIGURE OUTPUT ${idl_source} CONTENT
"// Generated from idl/*.idl at configure time.
#include <string>
#include <string_view>
namespace mmeloc::recorder_node {
std::string idl_file_text(std::string_view stem) {
@idl_cases@  return {};
}
}  // namespace mmeloc::recorder_node
" @ONLY)

mmeloc_add_executable(NAME mmeloc-recorder
  SOURCES main.cpp topic_catalog.cpp csv_rows.cpp record.cpp replay.cpp export.cpp ${idl_source}
  LINK mmeloc::recorder_core mmeloc::app mmeloc::dds mmeloc::stats CLI11::CLI11 spdlog::spdlog)
target_include_directories(mmeloc-recorder PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
