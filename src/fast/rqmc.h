// rqmc.h: randomized quasi-Monte Carlo points in the unit square, shared by the stratified
// estimators (mc-stratified, mc-cv): R independent replicates of an n-point Hammersley set
// (i / n, radical inverse base 2 of i), each under its own uniform Cranley-Patterson rotation.
// Every point is uniform on [0, 1)^2, so a replicate mean is unbiased and the R replicate means
// are independent: their spread is an honest standard error with R - 1 degrees of freedom.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fast/counter_rng.h"

namespace vkd::fast {

/// The van der Corput radical inverse of i in base 2 (bit reversal), in [0, 1).
inline double radical_inverse2(std::uint32_t i) {
  i = (i << 16) | (i >> 16);
  i = ((i & 0x00ff00ffu) << 8) | ((i & 0xff00ff00u) >> 8);
  i = ((i & 0x0f0f0f0fu) << 4) | ((i & 0xf0f0f0f0u) >> 4);
  i = ((i & 0x33333333u) << 2) | ((i & 0xccccccccu) >> 2);
  i = ((i & 0x55555555u) << 1) | ((i & 0xaaaaaaaau) >> 1);
  return double(i) * 0x1.0p-32;
}

/// v modulo 1 (a Cranley-Patterson rotation's wrap).
inline double frac01(double v) { return v - std::floor(v); }

/// Point i (0 <= i < n) of replicate r of the rotated n-point Hammersley set of query q: the
/// rotation of replicate r is (uniform01(seed, q, 2, r), uniform01(seed, q, 3, r)).
inline void rotated_hammersley(std::size_t n, std::size_t r, std::size_t i, std::uint64_t seed, std::uint64_t q,
                               double& u1, double& u2) {
  u1 = frac01(double(i) / double(n) + uniform01(seed, q, 2, r));
  u2 = frac01(radical_inverse2(std::uint32_t(i)) + uniform01(seed, q, 3, r));
}

/// The radical inverse of i in base 3, in [0, 1).
inline double radical_inverse3(std::uint64_t i) {
  double r = 0, f = 1.0 / 3.0;
  for (; i > 0; i /= 3, f /= 3.0) r += f * double(i % 3);
  return r;
}

/// Point i of replicate r of a rotated Halton sequence (bases 2, 3), rotation from streams
/// (stream, stream + 1) of (seed, q, ., r). Unlike the Hammersley set, every prefix of it is
/// well spread, so a factor may use its first m points of each replicate (each point is
/// uniform: any subset is unbiased).
inline void rotated_halton(std::size_t r, std::size_t i, std::uint64_t seed, std::uint64_t q, std::uint64_t stream,
                           double& u1, double& u2) {
  u1 = frac01(radical_inverse2(std::uint32_t(i)) + uniform01(seed, q, stream, r));
  u2 = frac01(radical_inverse3(i) + uniform01(seed, q, stream + 1, r));
}

}  // namespace vkd::fast
