# Unit tests sit under unit/<module>, DDS tests between processes under integration/, libFuzzer
# targets (built with clang, run for a bounded time) under fuzz/, whole-pipeline runs judged by exit
# codes under system/.
# Test doubles shared by several test directories (header-only).
add_library(mmeloc_test_support INTERFACE)
add_library(mmeloc::test_support ALIAS mmeloc_test_support)
target_include_directories(mmeloc_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support/include)

file(GLOB mmeloc_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/* ${CMAKE_CURRENT_SOURCE_DIR}/integration/* ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/* ${CMAKE_CURRENT_SOURCE_DIR}/system/*)
foreach(dir ${mmeloc_test_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
