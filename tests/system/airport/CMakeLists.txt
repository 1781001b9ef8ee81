# A two-pad airport under mmeloc-launch with the real services, watched by mmeloc-topic, once with
# multicast discovery and once through a Fast DDS Discovery Server.
# Loopback and shared memory only; judged by exit codes.
foreach(mode multicast discovery-server)
  add_test(NAME system.airport_two_pads_${mode}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/airport_two_pads.sh ${PROJECT_BINARY_DIR} ${mode}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(system.airport_two_pads_${mode} PROPERTIES LABELS system TIMEOUT 150
    RUN_SERIAL TRUE)
endforeach()
