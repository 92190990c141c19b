// Random numbers that are identical on every standard library: std::mt19937_64 is specified
// bit for bit, its distributions are not.
#pragma once

#include <random>

namespace rsym {

// Uniform double in [0,1) from the top 53 bits of one draw.
inline double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

}  // namespace rsym
