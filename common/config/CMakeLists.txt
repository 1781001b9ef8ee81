mmeloc_add_library(NAME config
  SOURCES src/reader.cpp
  PUBLIC_LINK yaml-cpp
  PRIVATE_LINK fmt::fmt)
