# Whole programs over DDS, judged by exit codes.
add_test(NAME system.world_sim_over_dds
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/world_sim_over_dds.sh ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.world_sim_over_dds PROPERTIES LABELS system TIMEOUT 60)
