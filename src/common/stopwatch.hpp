#pragma once
// Wall-clock intervals of the steady clock, as the MPC's telemetry and the video recorder's statistics report them.
#include <chrono>

namespace pinnpc {

using SteadyClock = std::chrono::steady_clock;

// Milliseconds from a to b.
inline double ms_between(SteadyClock::time_point a, SteadyClock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Milliseconds from t0 to now.
inline double ms_since(SteadyClock::time_point t0) { return ms_between(t0, SteadyClock::now()); }

}  // namespace pinnpc
