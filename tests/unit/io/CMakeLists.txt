mmeloc_add_unit_test(NAME test_io
  SOURCES test_serial.cpp
  LINK mmeloc::io util
  LABEL unit
  TIMEOUT 30)
