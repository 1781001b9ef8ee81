mmeloc_add_unit_test(NAME test_app SOURCES test_pacer.cpp test_start_number.cpp LINK mmeloc::app)
