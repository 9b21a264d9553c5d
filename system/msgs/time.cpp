#include "system/msgs/time.hpp"

#include <cmath>

namespace sylva::msgs {

TimeNs SecondsToNs(double seconds) { return static_cast<TimeNs>(std::llround(seconds * 1e9)); }

}  // namespace sylva::msgs
