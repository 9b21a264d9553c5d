#pragma once
// A perturbation of one kind over the window [start, end) s, for the perturbation tests.

#include "sim/perturb/perturbation.hpp"

namespace sylva::sim::testing {

template <class Kind>
Perturbation Window(Kind kind, double start, double end) {
  Perturbation p;
  p.kind = kind;
  p.start_s = start;
  p.end_s = end;
  return p;
}

}  // namespace sylva::sim::testing
