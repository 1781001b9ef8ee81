# Readers on every mmE-Loc topic of a partition, with one callback: mmeloc-topic-summary and
# mmeloc-topic share it.
mmeloc_add_library(NAME topic_tap SOURCES src/tap.cpp PUBLIC_LINK mmeloc::dds mmeloc::msgs)
