mmeloc_add_unit_test(NAME test_flight_link_core
  SOURCES test_crc.cpp test_framing.cpp test_messages.cpp test_frames.cpp test_link.cpp
          test_params.cpp
  LINK mmeloc::flight_link_core)
