# Deterministic random streams seeded by (scenario seed, component name): every draw of the
# generator and the simulator comes from here.
sylva_library(random SOURCES rng.cpp)
