# One folder per service: core/ (DDS-free algorithm library) + node/ (DDS wiring, main).
foreach(svc radar-driver event-driver tracker optimizer recorder flight-link)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${svc}/CMakeLists.txt)
    add_subdirectory(${svc})
  endif()
endforeach()
