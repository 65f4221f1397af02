# Found by fuzz/fuzz_scenario.cpp: a comma outside [ ] or { } made yaml-cpp 0.7 report
# an empty document at the same place forever, so YAML::LoadAll never returned.
,
