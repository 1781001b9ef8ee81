mmeloc_add_unit_test(NAME test_stats SOURCES test_stats.cpp LINK mmeloc::stats)
