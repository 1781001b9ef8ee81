mmeloc_add_library(NAME app SOURCES src/main.cpp PUBLIC_LINK mmeloc::config)
