mmeloc_add_unit_test(NAME test_app SOURCES test_pacer.cpp LINK mmeloc::app)
