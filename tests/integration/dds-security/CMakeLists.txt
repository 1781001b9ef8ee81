# DDS Security with the certificates deploy/security/make-certs.sh writes: who may speak, and who
# may not.
mmeloc_add_unit_test(NAME mmeloc_dds_security_tests
  SOURCES test_dds_security.cpp
  LINK mmeloc::dds
  LABEL integration
  TIMEOUT 120)

# What an eavesdropper on the airport network sees (loopback capture; needs CAP_NET_RAW, skipped
# without it). Its own program: it needs process-wide Fast DDS settings of its own.
mmeloc_add_unit_test(NAME mmeloc_dds_wire_tests
  SOURCES test_dds_wire.cpp
  LINK mmeloc::dds
  LABEL integration
  TIMEOUT 120)

# A secured peer that announces itself and then answers no handshake (test_dds_security.cpp).
add_executable(mmeloc_dds_stopped_peer stopped_peer.cpp)
target_link_libraries(mmeloc_dds_stopped_peer PRIVATE mmeloc::dds)
add_dependencies(mmeloc_dds_security_tests mmeloc_dds_stopped_peer)
target_compile_definitions(mmeloc_dds_security_tests PRIVATE
  MMELOC_STOPPED_PEER="$<TARGET_FILE:mmeloc_dds_stopped_peer>")
