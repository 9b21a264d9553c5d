#pragma once
// Time on the payload: signed 64-bit nanoseconds in some device's clock (docs/design.md).

#include <cstdint>

namespace sylva::msgs {

using TimeNs = std::int64_t;  // nanoseconds

constexpr TimeNs kNsPerSecond = 1'000'000'000;

// Seconds -> nanoseconds, rounded to the nearest nanosecond (ties away from zero).
TimeNs SecondsToNs(double seconds);

// Nanoseconds -> seconds.
constexpr double NsToSeconds(TimeNs ns) { return static_cast<double>(ns) * 1e-9; }

}  // namespace sylva::msgs
