# Flying the UAV: flight plans and loop routing, reference trajectories, the controller, the
# physics loop and the ground truth it records.
sylva_library(flight
  SOURCES reference_trajectory.cpp loop_router.cpp flight_plan.cpp controller.cpp flight.cpp ground_truth.cpp
  LIBS sylva::world sylva::msgs
  PRIVATE_LIBS fmt::fmt)
