# CCT against the simulators' labels on the shipped scenarios (the paper's figures). Each test
# simulates 1-2 s of one scenario through both simulators and the tracker core.
mmeloc_add_unit_test(NAME test_tracker_eval
  SOURCES test_tracker_eval.cpp
  LINK mmeloc::tracker_eval
  LABEL unit
  TIMEOUT 120)
