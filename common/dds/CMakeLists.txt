# DDS helpers shared by every node: participant from the QoS profiles, typed writers and readers,
# pad partitions, shutdown on SIGINT/SIGTERM, ServiceHealth publishing.
mmeloc_add_library(NAME dds
  SOURCES
    src/participant.cpp
    src/handshake_watch.cpp
    src/partition.cpp
    src/shutdown_signal.cpp
    src/health_publisher.cpp
    src/node_config.cpp
    src/node_cli.cpp
  PUBLIC_LINK mmeloc::msgs mmeloc::stats mmeloc::config fastrtps fastcdr Threads::Threads
  PRIVATE_LINK mmeloc::app spdlog::spdlog CLI11::CLI11)
target_compile_definitions(mmeloc_dds PRIVATE
  MMELOC_SHIPPED_QOS_FILE="${MMELOC_SOURCE_CONFIG_DIR}/qos/mmeloc_qos.xml")
