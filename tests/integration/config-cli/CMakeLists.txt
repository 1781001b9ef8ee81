mmeloc_add_unit_test(NAME test_config_cli SOURCES test_config_cli.cpp LABEL system)
add_dependencies(test_config_cli mmeloc-config-check)
target_compile_definitions(test_config_cli PRIVATE
  CONFIG_CHECK_EXE="$<TARGET_FILE:mmeloc-config-check>")
