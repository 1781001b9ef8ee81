# DDS Security with the certificates deploy/security/make-certs.sh writes: who may speak, and who
# may not (issue 10).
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
