mmeloc_add_unit_test(NAME test_radar_driver_core
  SOURCES
    test_uart_tlv_parser.cpp
    test_uart_tlv_writer.cpp
    test_chirp_config.cpp
    test_cfg_sender.cpp
    test_dca1000_reader.cpp
    test_fmcw_processor.cpp
    alloc_counter.cpp
  LINK mmeloc::radar_core mmeloc::geometry mmeloc::config mmeloc::test_support
  LABEL unit)

