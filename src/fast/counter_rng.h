// counter_rng.h: counter-based random numbers. A uniform number is a pure function of its key
// (seed, query, stream, index), so results do not depend on the order or thread that draws them.
#pragma once
#include <cstdint>

namespace vkd::fast {

/// SplitMix64's finalizer (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
inline std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// A uniform double in [0, 1) (53 random bits) for the key (seed, query, stream, index).
/// `stream` separates uses (e.g. sample index and dimension, or replicate shifts).
inline double uniform01(std::uint64_t seed, std::uint64_t query, std::uint64_t stream, std::uint64_t index) {
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ query);
  h = splitmix64(h ^ stream);
  h = splitmix64(h ^ index);
  return double(h >> 11) * 0x1.0p-53;
}

}  // namespace vkd::fast
