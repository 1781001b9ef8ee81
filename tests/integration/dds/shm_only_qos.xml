<?xml version="1.0" encoding="UTF-8"?>
<!--
  Test-only participant with shared memory as its only transport: data between two processes with
  this profile cannot have travelled any other way. Loaded next to config/qos/mmeloc_qos.xml, whose
  writer and reader profiles the tests use unchanged.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>mmeloc_test_shm</transport_id>
        <type>SHM</type>
        <segment_size>67108864</segment_size>
        <port_queue_capacity>4096</port_queue_capacity>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="mmeloc_test_shm_only">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>mmeloc_test_shm</transport_id>
        </userTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
