# Perturbations: typed, time-windowed, applied to what the sensor models produce.
sylva_library(perturb
  SOURCES perturbation.cpp apply.cpp
  LIBS sylva::sensors sylva::world sylva::random sylva::msgs)
