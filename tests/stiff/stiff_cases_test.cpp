// Tests of the exact path and of closed-form on every case of cases/stiff/ (issue 6): invariants
// (no negative term, observer <= full and ancestors <= observer termwise, finite rounding), the
// closed forms the cases carry ("expect", exact SqrtSum equality), exact invariance under vertex
// permutation, orientation, triangle order, exact translation and exact 1-to-4 splitting, and
// closed-form's relative error against the exact factor (<= 1e-12).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "vkd/case.h"
#include "vkd/closed_form.h"
#include "vkd/exact_domains.h"

using namespace vkd;

namespace {

std::vector<std::string> stiff_cases() {
  std::vector<std::string> v;
  for (const auto& e : std::filesystem::directory_iterator(std::string(VKD_SOURCE_DIR) + "/cases/stiff"))
    if (e.path().extension() == ".json") v.push_back(e.path().string());
  std::sort(v.begin(), v.end());
  return v;
}

std::string name_of(const std::string& p) { return std::filesystem::path(p).stem().string(); }

struct Factors {
  std::vector<SqrtSum> full, observer;            // per query
  std::vector<std::vector<SqrtSum>> ancestors;    // per query, per ancestor
  std::vector<SqrtSum> area_full;
};

Factors exact_factors(const Scene& s, const Case& c, const std::vector<Query>& qs, const std::optional<Vec3>& y) {
  ExactReference ref(s);
  Factors f;
  for (const auto& q : qs) {
    ExactQueryResult r = ref.query(c.kernel, q.x, y, q.ancestors, {});
    f.full.push_back(r.full.factor);
    f.area_full.push_back(r.full.area);
    f.observer.push_back(r.observer ? r.observer->factor : SqrtSum{});
    f.ancestors.emplace_back();
    for (const auto& a : r.ancestors) f.ancestors.back().push_back(a.factor);
  }
  return f;
}

/// Exact equality of two sums of square roots. SqrtSum removes only small square factors from its
/// radicands, so equal values may be written with different radicands: terms whose radicands m, r
/// have a perfect-square product are merged (c sqrt(m) = c sqrt(m r) / r sqrt(r)); square roots of
/// integers whose pairwise products are not squares are linearly independent over the rationals,
/// so the values are equal exactly when every merged coefficient of the difference is 0.
bool equal(const SqrtSum& a, const SqrtSum& b) {
  std::vector<std::pair<mpz_class, mpq_class>> cls;  // representative radicand, coefficient
  auto put = [&](const mpz_class& m, const mpq_class& c) {
    for (auto& [r, k] : cls) {
      const mpz_class mr = m * r;
      if (mpz_perfect_square_p(mr.get_mpz_t())) {
        mpz_class root;
        mpz_sqrt(root.get_mpz_t(), mr.get_mpz_t());
        mpq_class f(root, r);
        f.canonicalize();
        k += c * f;
        return;
      }
    }
    cls.push_back({m, c});
  };
  for (const auto& [m, c] : a.terms()) put(m, c);
  for (const auto& [m, c] : b.terms()) put(m, -c);
  for (const auto& [r, k] : cls)
    if (k != 0) return false;
  return true;
}
bool equal(const std::vector<SqrtSum>& a, const std::vector<SqrtSum>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!equal(a[i], b[i])) return false;
  return true;
}
bool equal(const std::vector<std::vector<SqrtSum>>& a, const std::vector<std::vector<SqrtSum>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!equal(a[i], b[i])) return false;
  return true;
}

bool same(const Factors& a, const Factors& b) {
  return equal(a.full, b.full) && equal(a.observer, b.observer) && equal(a.ancestors, b.ancestors) &&
         equal(a.area_full, b.area_full);
}

SqrtSum expected(const Expectation& e) {
  SqrtSum s;
  for (const auto& [c, r] : e.terms) {
    mpq_class cq(c), rq(r);
    cq.canonicalize();
    rq.canonicalize();
    s.add(cq, rq);
  }
  return s;
}

bool no_negative(const SqrtSum& s) {
  for (const auto& [m, c] : s.terms())
    if (m < 1 || c <= 0) return false;
  double d = s.to_double();
  return std::isfinite(d) && d >= 0;
}

/// Maps every point of a case exactly (returns false when some image is not a double).
template <class F>
bool map_case(const Case& c, Scene& s, std::vector<Query>& qs, std::optional<Vec3>& y, F f) {
  bool ok = true;
  auto m = [&](const Vec3& p) {
    Vec3 r;
    ok = f(p, r) && ok;
    return r;
  };
  s = c.scene;
  for (auto& t : s.triangles)
    for (auto& p : t) p = m(p);
  qs = c.queries;
  for (auto& q : qs) {
    q.x = m(q.x);
    for (auto& a : q.ancestors) a = m(a);
  }
  y = c.observer;
  if (y) *y = m(*y);
  return ok;
}

}  // namespace

TEST_CASE("stiff cases: the exact path holds its invariants and meets every closed form exactly", "[stiff][exact]") {
  const auto cases = stiff_cases();
  REQUIRE(cases.size() >= 20);
  int closed_forms = 0;
  for (const auto& path : cases) {
    INFO("case " << path);
    Case c = load_case(path);
    Factors f = exact_factors(c.scene, c, c.queries, c.observer);
    for (std::size_t qi = 0; qi < c.queries.size(); ++qi) {
      INFO("query " << qi);
      CHECK(no_negative(f.full[qi]));
      CHECK(no_negative(f.area_full[qi]));
      if (c.observer) {
        CHECK(no_negative(f.observer[qi]));
        CHECK(f.observer[qi].termwise_le(f.full[qi]));
        for (const auto& a : f.ancestors[qi]) {
          CHECK(no_negative(a));
          CHECK(a.termwise_le(f.observer[qi]));
        }
      }
      for (const auto& e : c.queries[qi].expect) {
        INFO("expected " << e.factor << (e.index >= 0 ? "[" + std::to_string(e.index) + "]" : std::string()));
        const SqrtSum& got = e.factor == "full"       ? f.full[qi]
                             : e.factor == "observer" ? f.observer[qi]
                                                      : f.ancestors[qi][std::size_t(e.index)];
        const SqrtSum want = expected(e);
        INFO("got " << got.to_decimal(30) << " want " << (want.is_zero() ? std::string("0") : want.to_decimal(30)));
        CHECK(equal(got, want));
        ++closed_forms;
      }
    }
  }
  std::cout << "stiff cases: " << cases.size() << " cases, " << closed_forms << " closed forms met exactly\n";
  CHECK(closed_forms >= 30);
}

TEST_CASE("stiff cases: exact invariance under permutation, orientation, order, translation and splitting", "[stiff][exact][invariance]") {
  int translated = 0, split = 0;
  for (const auto& path : stiff_cases()) {
    INFO("case " << path);
    Case c = load_case(path);
    Factors base = exact_factors(c.scene, c, c.queries, c.observer);
    {  // cyclic vertex permutation, reversed orientation, reversed triangle order
      Scene s = c.scene;
      for (auto& t : s.triangles) t = {t[2], t[1], t[0]};
      std::reverse(s.triangles.begin(), s.triangles.end());
      CHECK(same(base, exact_factors(s, c, c.queries, c.observer)));
      for (auto& t : s.triangles) t = {t[1], t[2], t[0]};
      CHECK(same(base, exact_factors(s, c, c.queries, c.observer)));
    }
    // translation by a vector of powers of two, applied only when every image is exact
    for (double d : {0.5, 1024.0, 0x1p-20}) {
      Scene s;
      std::vector<Query> qs;
      std::optional<Vec3> y;
      const Vec3 T = {d, -2 * d, 4 * d};
      bool exact_map = map_case(c, s, qs, y, [&](const Vec3& p, Vec3& r) {
        bool ok = true;
        for (int m = 0; m < 3; ++m) {
          r[m] = p[m] + T[m];
          ok = ok && mpq_class(r[m]) == mpq_class(p[m]) + mpq_class(T[m]);
        }
        return ok;
      });
      if (!exact_map) continue;
      ++translated;
      CHECK(same(base, exact_factors(s, c, qs, y)));
      break;
    }
    {  // split every triangle into four at its edge midpoints, when the midpoints are exact doubles
      Scene s;
      bool ok = true;
      auto mid = [&](const Vec3& a, const Vec3& b) {
        Vec3 r;
        for (int m = 0; m < 3; ++m) {
          r[m] = a[m] * 0.5 + b[m] * 0.5;
          ok = ok && mpq_class(r[m]) == (mpq_class(a[m]) + mpq_class(b[m])) / 2;
        }
        return r;
      };
      for (const auto& t : c.scene.triangles) {
        Vec3 ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
        s.triangles.push_back({t[0], ab, ca});
        s.triangles.push_back({ab, t[1], bc});
        s.triangles.push_back({ca, bc, t[2]});
        s.triangles.push_back({ab, bc, ca});
      }
      if (ok) {
        ++split;
        Factors f = exact_factors(s, c, c.queries, c.observer);
        CHECK(same(f, base));
      }
    }
  }
  std::cout << "stiff cases: " << translated << " translated exactly, " << split << " split exactly\n";
  CHECK(translated >= 15);
  CHECK(split >= 15);
}

TEST_CASE("stiff cases: closed-form in double within 1e-12 of the exact factor", "[stiff][closed-form]") {
  double worst = 0;
  std::string worst_case;
  for (const auto& path : stiff_cases()) {
    Case c = load_case(path);
    ExactReference ref(c.scene);
    for (std::size_t qi = 0; qi < c.queries.size(); ++qi) {
      const auto& q = c.queries[qi];
      const ExactQueryResult r = ref.query(c.kernel, q.x, std::nullopt, {}, {});
      const double ex = r.full.factor.to_double(), exa = r.full.area.to_double();
      const ClosedForm cf = closed_form_full(c.scene.triangles, c.kernel, q.x);
      INFO(name_of(path) << " query " << qi << ": closed-form " << cf.full << " exact " << ex << " area " << cf.area
                         << " exact area " << exa);
      const double rel = ex == 0 ? (cf.full == 0 ? 0 : INFINITY) : std::fabs(cf.full - ex) / ex;
      const double rela = exa == 0 ? (cf.area == 0 ? 0 : INFINITY) : std::fabs(cf.area - exa) / exa;
      CHECK(rel <= 1e-12);
      CHECK(rela <= 1e-12);
      if (std::max(rel, rela) >= worst) {
        worst = std::max(rel, rela);
        worst_case = name_of(path);
      }
    }
  }
  std::cout << "stiff cases: closed-form worst relative error " << worst << " (" << worst_case << ")\n";
}
