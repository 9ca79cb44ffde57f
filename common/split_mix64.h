// SplitMix64 (Steele, Lea and Flood 2014), the one seed mixer of the project: derives independent
// seeds for plans, windows, training steps and generated episodes from one run seed.
#pragma once

#include <cstdint>

namespace sage {

// One SplitMix64 step: the state advanced by the golden-ratio increment, then the finalizer.
// Neighbouring inputs give uncorrelated outputs, so `SplitMix64(seed ^ index)` and
// `SplitMix64(seed + k * increment)` are independent streams.
inline constexpr uint64_t kSplitMix64Increment = 0x9E3779B97F4A7C15ULL;

inline uint64_t SplitMix64(uint64_t x) {
  x += kSplitMix64Increment;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace sage
