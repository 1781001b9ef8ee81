# mmeloc-topic: list / hz / bw / echo / status of the mmE-Loc topics, in the habits of `ros2 topic`.
mmeloc_add_executable(NAME mmeloc-topic SOURCES main.cpp
  LINK mmeloc::app mmeloc::dds mmeloc::topic_tap mmeloc::stats CLI11::CLI11 fastrtps)
