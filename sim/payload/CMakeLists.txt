# The payload as its devices send it: every stream simulated, perturbed and stamped (used by
# `sylva run`, `sylva export` and the hardware-in-the-loop server).
sylva_library(payload
  SOURCES sensors_config.cpp payload.cpp
  LIBS sylva::perturb sylva::sensors sylva::flight sylva::world)
