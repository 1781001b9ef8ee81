# Identity of pad B on the airport's DDS domain, shared by every service of the pad
# (each service's own YAML holds only its algorithm's parameters).
version: 1
dds:
  domain_id: 0                        # one domain per airport, 0..232
  pad_id: B                           # partition pad.B
  qos_file: config/qos/mmeloc_qos.xml
  participant_profile: mmeloc_participant
