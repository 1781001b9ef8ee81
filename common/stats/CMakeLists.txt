mmeloc_add_library(NAME stats SOURCES src/stats.cpp)
