mmeloc_add_library(NAME app SOURCES src/main.cpp src/pacer.cpp PUBLIC_LINK mmeloc::config)
