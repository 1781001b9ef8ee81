# The in-process evaluation: method names, the optimizer node's conversion rules, an end-to-end
# run of the indoor default (locates, repeats exactly), and the command line (JSON fields,
# method-name errors).
mmeloc_add_unit_test(NAME test_evaluate_run
  SOURCES test_run.cpp test_cli.cpp test_report.cpp
  LINK mmeloc::evaluate_report mmeloc::evaluate_run mmeloc::test_support
  LABEL unit
  TIMEOUT 120)
target_compile_definitions(test_evaluate_run PRIVATE
  MMELOC_EVALUATE_TOOL="$<TARGET_FILE:mmeloc-evaluate>")
add_dependencies(test_evaluate_run mmeloc-evaluate)
