# The secure deployment profile: refusal without certificates, the pad A chain and the recorder
# secured with them, an unauthenticated monitor left blind. Judged by exit codes.
add_test(NAME system.secure_airport
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/secure_airport.sh ${PROJECT_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.secure_airport PROPERTIES LABELS system TIMEOUT 240 RUN_SERIAL TRUE)
