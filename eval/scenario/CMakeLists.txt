# A scenario: forest, flight, payload, perturbations, the stack's settings; loaded strictly from
# YAML with --set overrides, written back fully resolved.
sylva_library(scenario
  SOURCES scenario.cpp
  LIBS sylva::config sylva::payload sylva::perturb sylva::flight sylva::world sylva::scenes sylva::system)
