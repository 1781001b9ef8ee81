# The in-process, deterministic evaluation (DDS-free): simulated sensors, CCT, GAJO and the
# baselines on one scenario, aligned to ground truth; results as JSON.
mmeloc_add_library(NAME evaluate_run
  SOURCES src/run.cpp src/results_json.cpp
  PUBLIC_LINK mmeloc::evaluation mmeloc::optimizer_core mmeloc::tracker_core
  PRIVATE_LINK mmeloc::evaluate_core mmeloc::tracker_eval mmeloc::scenario mmeloc::stats
               mmeloc::geometry fmt::fmt)
