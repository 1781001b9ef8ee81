mmeloc_add_benchmark(NAME bench_event_sim SOURCES bench_event_sim.cpp LINK mmeloc::event_sim)
