mmeloc_add_benchmark(NAME bench_event_codec SOURCES bench_event_codec.cpp LINK mmeloc::event_codec)
