# The evaluation's method engine (engine.hpp: CCT, GAJO and the baselines fed by an input source,
# aligned to ground truth) and the in-process, deterministic evaluation on the simulator (run.hpp);
# results as JSON. DDS-free.
mmeloc_add_library(NAME evaluate_run
  SOURCES src/engine.cpp src/run.cpp src/results_json.cpp
  PUBLIC_LINK mmeloc::evaluation mmeloc::optimizer_core mmeloc::tracker_core
              mmeloc::evaluate_core mmeloc::scenario mmeloc::geometry
  PRIVATE_LINK mmeloc::tracker_eval mmeloc::stats fmt::fmt)
