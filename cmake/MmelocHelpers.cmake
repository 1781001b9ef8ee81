# One helper per kind of component, so every target gets the same flags and test registration.

# Target-scoped warnings for our own code (never for generated code).
function(mmeloc_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
endfunction()

# mmeloc_add_library(NAME <name> SOURCES ... [PUBLIC_LINK ...] [PRIVATE_LINK ...])
# A library `mmeloc_<name>` with alias `mmeloc::<name>` and public headers in ./include.
function(mmeloc_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PUBLIC_LINK;PRIVATE_LINK" ${ARGN})
  set(target mmeloc_${ARG_NAME})
  if(ARG_SOURCES)
    add_library(${target} STATIC ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_LINK} PRIVATE ${ARG_PRIVATE_LINK})
    mmeloc_warnings(${target})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC_LINK})
  endif()
  add_library(mmeloc::${ARG_NAME} ALIAS ${target})
endfunction()

# mmeloc_add_executable(NAME <name> SOURCES ... LINK ...)
function(mmeloc_add_executable)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LINK" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LINK})
  mmeloc_warnings(${ARG_NAME})
endfunction()

# mmeloc_add_unit_test(NAME <name> SOURCES ... LINK ... [LABEL unit|integration|system] [TIMEOUT s])
# GoogleTest executable, each TEST discovered as its own CTest test, run from the source tree so
# tests can name shipped files (config/...) by relative path.
function(mmeloc_add_unit_test)
  cmake_parse_arguments(ARG "" "NAME;LABEL;TIMEOUT" "SOURCES;LINK" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LINK} GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_definitions(${ARG_NAME} PRIVATE
    MMELOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MMELOC_BINARY_DIR="${PROJECT_BINARY_DIR}")
  mmeloc_warnings(${ARG_NAME})
  gtest_discover_tests(${ARG_NAME}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

# mmeloc_add_benchmark(NAME <name> SOURCES ... LINK ...)
function(mmeloc_add_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LINK" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LINK} benchmark::benchmark)
  target_compile_definitions(${ARG_NAME} PRIVATE MMELOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mmeloc_warnings(${ARG_NAME})
endfunction()
