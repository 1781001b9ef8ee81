mmeloc_add_unit_test(NAME test_config SOURCES test_reader.cpp LINK mmeloc::config)
