#pragma once
// Seeded draws that are the same on every platform (std::uniform_real_distribution's are not).
#include <random>

namespace pinnpc {

// u ∈ [0, 1) from the generator's top 53 bits.
inline double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

}  // namespace pinnpc
