// Photon tracing: energy conservation on closed white (and grey) furnace boxes, against the
// emitted power and rho^k with a z-test on the per-path variance; ancestors; thread independence.
#include <catch2/catch.hpp>
#include <tbb/global_control.h>

#include <cmath>

#include "fast/embree_scene.h"
#include "render/photon_tracer.h"

using namespace vkd;
using namespace vkd::render;

namespace {

// The inside of the closed box [0,1]^3 (two triangles per face).
std::vector<Triangle> closed_box() {
  std::vector<Triangle> t;
  auto quad = [&](Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
    t.push_back({a, b, c});
    t.push_back({a, c, d});
  };
  quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0});
  quad({0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1});
  quad({0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1});
  quad({0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1});
  quad({0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1});
  quad({1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1});
  return t;
}

RenderCase furnace(double rho, bool area) {
  RenderCase rc;
  rc.albedo.assign(12, rho);
  if (area) rc.areas.push_back({0, 3.0});  // the floor's first triangle: normal +z, emits into the box
  else rc.points.push_back({{0.3, 0.6, 0.45}, 50.0});
  return rc;
}

}  // namespace

TEST_CASE("photon tracing conserves energy in a closed furnace box", "[render][statistics]") {
  const auto tris = closed_box();
  fast::EmbreeScene rays(tris);
  for (double rho : {1.0, 0.5}) {
    for (bool area : {false, true}) {
      RenderCase rc = furnace(rho, area);
      TraceSettings s;
      s.paths = 40000;
      s.seed = 7;
      const TraceResult r = trace_photons(tris, rays, rc, s);
      const double phi = area ? M_PI * 3.0 * 0.5 : 50.0;
      CHECK(r.emitted == Approx(phi).epsilon(1e-12));
      // a closed box: only a bounce starting within bounce_tnear (1e-6 diagonals) of a corner can
      // start beyond the adjacent wall and leave
      INFO("escaped " << r.escaped << " of " << s.paths);
      CHECK(r.escaped <= s.paths / 10000);
      REQUIRE(r.bounce_sum.size() > 5);
      // bounce 0: every path hits the box with its full power, exactly
      CHECK(r.bounce_sum[0] == Approx(phi).epsilon(1e-9));
      for (std::size_t k = 1; k <= 5; ++k) {
        const double expected = phi * std::pow(rho, double(k));
        const double N = double(s.paths);
        const double mean = r.bounce_sum[k] / N;
        const double var = (r.bounce_sq[k] / N - mean * mean) * N / (N - 1);
        const double se = std::sqrt(N * var);
        const double z = (r.bounce_sum[k] - expected) / se;
        INFO("rho " << rho << " area " << area << " bounce " << k << ": stored " << r.bounce_sum[k] << " expected "
                    << expected << " z " << z);
        CHECK(se > 0);
        CHECK(std::fabs(z) < 4.0);
      }
    }
  }
}

TEST_CASE("direct photons have the light as ancestor, later ones the previous hit", "[render]") {
  const auto tris = closed_box();
  fast::EmbreeScene rays(tris);
  RenderCase rc = furnace(0.8, false);
  TraceSettings s;
  s.paths = 200;
  const TraceResult r = trace_photons(tris, rays, rc, s);
  REQUIRE(r.photons.size() == r.depth.size());
  for (std::size_t i = 0; i < r.photons.size(); ++i) {
    const Photon& p = r.photons[i];
    // the incident direction is the unit vector from the ancestor to p
    const Vec3 d = p.p - p.ancestor;
    const double l = std::sqrt(dot(d, d));
    CHECK(std::sqrt(dot(p.incident, p.incident)) == Approx(1).epsilon(1e-12));
    for (int m = 0; m < 3; ++m) CHECK(p.incident[m] == Approx(d[m] / l).margin(1e-6));
    if (r.depth[i] == 0) CHECK(p.ancestor == rc.points[0].position);
    else {
      REQUIRE(i > 0);
      CHECK(p.ancestor == r.photons[i - 1].p);  // paths are stored vertex after vertex
    }
    // on its triangle's plane, exactly (axis-aligned box)
    const Triangle& T = tris[p.tri];
    bool on = false;
    for (int m = 0; m < 3; ++m) on = on || (T[0][m] == T[1][m] && T[1][m] == T[2][m] && p.p[m] == T[0][m]);
    CHECK(on);
  }
}

TEST_CASE("photon maps are identical with 1 and 2 threads", "[render][determinism]") {
  const auto tris = closed_box();
  fast::EmbreeScene rays(tris);
  RenderCase rc = furnace(0.7, false);
  TraceSettings s;
  s.paths = 5000;
  s.seed = 3;
  s.iteration = 2;
  TraceResult a, b;
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
    a = trace_photons(tris, rays, rc, s);
  }
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 2);
    b = trace_photons(tris, rays, rc, s);
  }
  REQUIRE(a.photons.size() == b.photons.size());
  for (std::size_t i = 0; i < a.photons.size(); ++i) {
    CHECK(a.photons[i].p == b.photons[i].p);
    CHECK(a.photons[i].ancestor == b.photons[i].ancestor);
    CHECK(a.photons[i].power == b.photons[i].power);
    CHECK(a.photons[i].tri == b.photons[i].tri);
  }
  s.seed = 4;  // and a different seed gives a different map
  TraceResult c = trace_photons(tris, rays, rc, s);
  CHECK(!(c.photons.size() == a.photons.size() && c.photons[0].p == a.photons[0].p));
}
