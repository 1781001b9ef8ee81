# Serial lines (termios) shared by the radar driver and the flight link.
mmeloc_add_library(NAME io SOURCES src/serial.cpp)
