mmeloc_add_unit_test(NAME test_event_codec
  SOURCES
    test_evt3_decoder.cpp
    test_evt2_decoder.cpp
    test_raw_header.cpp
    test_encoders.cpp
    test_text_dat.cpp
    test_file_source.cpp
    test_issue_reporting.cpp
    test_real_data.cpp
  LINK mmeloc::event_codec
  LABEL unit)

