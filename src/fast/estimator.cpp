#include "fast/estimator.h"

#include "fast/sample_table.h"

namespace vkd::fast {

std::unique_ptr<Estimator> make_mc();
std::unique_ptr<Estimator> make_mc_stratified();
std::unique_ptr<Estimator> make_mc_cv();

std::unique_ptr<Estimator> make_estimator(FactorMethod m) {
  switch (m) {
    case FactorMethod::Mc: return make_mc();
    case FactorMethod::McStratified: return make_mc_stratified();
    case FactorMethod::McCv: return make_mc_cv();
    default: return nullptr;
  }
}

std::unique_ptr<Estimator> make_estimator(const std::string& name) {
  for (const auto& [n, m] : kFactorMethodNames)
    if (name == n) return make_estimator(m);
  return nullptr;
}

std::vector<ClippedPiece> box_pieces(const FastScene& s, const KernelBox& k, const Vec3& x, bool integrate) {
  const std::vector<std::size_t> cand = s.rays.triangles_near_box(x - k.h, x + k.h);
  return clipped_pieces(s.triangles, k, x, &cand, integrate);
}

QueryEstimate new_estimate(const std::vector<ClippedPiece>& pieces, std::size_t samples) {
  QueryEstimate e;
  e.samples = long(samples);
  for (const auto& p : pieces) e.area_full += p.area;
  return e;
}

void finish_estimate(QueryEstimate& e, std::size_t M, const std::function<Value(std::size_t)>& value,
                     const std::function<double(std::size_t)>& area, std::chrono::steady_clock::time_point t0) {
  fill_visible_factors(e, M, value, area);
  e.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Value scaled_mean(double A, std::size_t n, const std::function<double(std::size_t)>& g) {
  const MeanSe m = mean_se(0, n, g);
  return {A * m.mean, A > 0 ? A * m.se : 0.0};
}

void fill_visible_factors(QueryEstimate& e, std::size_t M, const std::function<Value(std::size_t)>& value,
                          const std::function<double(std::size_t)>& area) {
  if (M <= 1) return;
  e.observer = value(1);
  e.area_observer = area(M + 1);
  for (std::size_t j = 2; j < M; ++j) {
    e.ancestors.push_back(value(j));
    e.area_ancestors.push_back(area(M + j));
  }
}

std::vector<std::string> estimator_names() {
  std::vector<std::string> v;
  for (const auto& [n, m] : kFactorMethodNames)
    if (is_stochastic(m)) v.push_back(n);
  return v;
}

}  // namespace vkd::fast
