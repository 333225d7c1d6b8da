// brute_force.h: an independent estimate of visible-domain factors for the tests: uniform samples
// on the clipped surfaces (the full domain's pieces), each tested point-to-point with exact
// segment tests (ExactReference::visible), never with the polygon splitting under test.
#pragma once
#include <catch2/catch.hpp>

#include <gmpxx.h>

#include <cmath>
#include <map>
#include <random>

#include "vkd/exact_domains.h"

namespace vkd::test {

struct BruteForce {
  double observer = 0, observer_se = 0;
  std::vector<double> ancestors, ancestors_se;
};

inline BruteForce brute_force(const ExactReference& ref, const KernelBox& k, const Vec3& x, const Vec3& y,
                              const std::vector<Vec3>& ancestors, int N, std::uint64_t seed) {
  ExactOptions opt;
  opt.keep_pieces = true;
  auto r = ref.query(k, x, std::nullopt, {}, {}, opt);
  struct Tri {
    Vec3 p0, p1, p2;
    std::size_t t;
  };
  std::vector<Tri> fan;
  std::vector<double> w;
  double A = 0;
  for (const auto& piece : r.full.pieces) {
    const auto& ring = piece.rings[0];
    for (std::size_t i = 1; i + 1 < ring.size(); ++i) {
      Vec3 n = cross(ring[i] - ring[0], ring[i + 1] - ring[0]);
      double ar = 0.5 * std::sqrt(dot(n, n));
      fan.push_back({ring[0], ring[i], ring[i + 1], piece.triangle});
      w.push_back(ar);
      A += ar;
    }
  }
  BruteForce out;
  if (fan.empty()) {
    out.ancestors.assign(ancestors.size(), 0);
    out.ancestors_se.assign(ancestors.size(), 0);
    return out;
  }
  // Triangles coplanar with a sample's own triangle (duplicates, coplanar neighbours) do not block
  // by the contract, but the sample, rounded to double, may lie a hair behind their plane: exclude
  // them too, decided exactly (double filter, rational fallback).
  std::map<std::size_t, std::vector<std::size_t>> coplanar;
  const auto& tris = ref.scene().triangles;
  for (const auto& f : fan) {
    if (coplanar.count(f.t)) continue;
    auto& list = coplanar[f.t];
    list.push_back(f.t);
    const Triangle& T = tris[f.t];
    const Vec3 n = cross(T[1] - T[0], T[2] - T[0]);
    const double nn = std::sqrt(dot(n, n));
    for (std::size_t o = 0; o < tris.size(); ++o) {
      if (o == f.t) continue;
      bool maybe = true;
      for (int v = 0; v < 3 && maybe; ++v) {
        Vec3 d = tris[o][v] - T[0];
        maybe = std::fabs(dot(n, d)) <= 1e-9 * nn * (std::sqrt(dot(d, d)) + 1e-300) + 1e-300;
      }
      if (!maybe) continue;
      mpq_class e1[3], e2[3], N[3];
      for (int m = 0; m < 3; ++m) {
        e1[m] = mpq_class(T[1][m]) - mpq_class(T[0][m]);
        e2[m] = mpq_class(T[2][m]) - mpq_class(T[0][m]);
      }
      N[0] = e1[1] * e2[2] - e1[2] * e2[1];
      N[1] = e1[2] * e2[0] - e1[0] * e2[2];
      N[2] = e1[0] * e2[1] - e1[1] * e2[0];
      bool cop = true;
      for (int v = 0; v < 3 && cop; ++v) {
        mpq_class d = 0;
        for (int m = 0; m < 3; ++m) d += N[m] * (mpq_class(tris[o][v][m]) - mpq_class(T[0][m]));
        cop = d == 0;
      }
      if (cop) list.push_back(o);
    }
  }
  std::mt19937_64 rng(seed);
  std::discrete_distribution<std::size_t> pick(w.begin(), w.end());
  std::uniform_real_distribution<double> U01(0, 1);
  const std::size_t M = 1 + ancestors.size();
  std::vector<double> s1(M, 0), s2(M, 0);
  for (int i = 0; i < N; ++i) {
    const Tri& f = fan[pick(rng)];
    double u = U01(rng), v = U01(rng);
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    Vec3 p = f.p0 + u * (f.p1 - f.p0) + v * (f.p2 - f.p0);
    double K = kernel_value(k, x, p);
    if (K == 0) continue;
    const auto& excl = coplanar[f.t];
    bool vy = ref.visible(y, p, excl);
    if (!vy) continue;
    s1[0] += A * K;
    s2[0] += A * K * A * K;
    for (std::size_t j = 0; j < ancestors.size(); ++j)
      if (ref.visible(ancestors[j], p, excl)) {
        s1[j + 1] += A * K;
        s2[j + 1] += A * K * A * K;
      }
  }
  auto ms = [&](std::size_t c, double& m, double& se) {
    m = s1[c] / N;
    se = std::sqrt(std::max(0.0, s2[c] / N - m * m) / (N - 1));
  };
  ms(0, out.observer, out.observer_se);
  out.ancestors.resize(ancestors.size());
  out.ancestors_se.resize(ancestors.size());
  for (std::size_t j = 0; j < ancestors.size(); ++j) ms(j + 1, out.ancestors[j], out.ancestors_se[j]);
  return out;
}

/// z-score of an exact value against a brute-force estimate (0 when both are exactly zero).
inline double zscore(double estimate, double se, double exact) {
  if (se == 0) return estimate == exact ? 0.0 : (std::fabs(estimate - exact) <= 1e-12 * std::fabs(exact) ? 0.0 : 1e9);
  return (estimate - exact) / se;
}

}  // namespace vkd::test
