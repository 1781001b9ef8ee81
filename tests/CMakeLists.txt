# Unit tests sit under unit/<module>, DDS tests between processes under integration/, libFuzzer
# targets (built with clang, run for a bounded time) under fuzz/, whole-pipeline runs judged by exit
# codes under system/.
file(GLOB mmeloc_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/* ${CMAKE_CURRENT_SOURCE_DIR}/integration/* ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/* ${CMAKE_CURRENT_SOURCE_DIR}/system/*)
foreach(dir ${mmeloc_test_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
