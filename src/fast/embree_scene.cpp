#include "fast/embree_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vkd::fast {

namespace {

int sign(double d) { return (d > 0) - (d < 0); }

// orientation of d relative to the plane through a, b, c (sign of det[b-a, c-a, d-a]).
int orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return sign(dot(cross(b - a, c - a), d - a));
}

// The reference's `blocks` test (exact_domains.cpp) in double: the open segment (v, p) crosses
// triangle T strictly.
bool blocks(const Triangle& T, const Vec3& v, const Vec3& p) {
  const int o1 = orient(T[0], T[1], T[2], v), o2 = orient(T[0], T[1], T[2], p);
  if (o1 == 0 || o2 == 0 || o1 == o2) return false;
  const int s1 = orient(v, p, T[0], T[1]), s2 = orient(v, p, T[1], T[2]), s3 = orient(v, p, T[2], T[0]);
  const bool has_pos = s1 > 0 || s2 > 0 || s3 > 0, has_neg = s1 < 0 || s2 < 0 || s3 < 0;
  return !(has_pos && has_neg);
}

// The intersect context extended with the query: Embree passes the context to the filter.
struct QueryContext {
  RTCIntersectContext ctx;
  const std::vector<Triangle>* tris;
  const Vec3* v;
  const Vec3* p;
  unsigned exclude;
};

void occlusion_filter(const RTCFilterFunctionNArguments* args) {
  const auto* q = reinterpret_cast<const QueryContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    if (prim == q->exclude || !blocks((*q->tris)[prim], *q->v, *q->p)) args->valid[i] = 0;
  }
}

// The point query's user data: the candidates so far and, with bbox_test (box_candidates), the
// box (scene units, already enlarged by the query's rounding margin) that a candidate's
// bounding box must meet; past `max` candidates the search stops.
struct NearBox {
  std::vector<std::size_t>* out;
  const std::vector<Triangle>* tris;
  bool bbox_test;
  Vec3 lo, hi;
  std::size_t max;
};

bool collect_primitive(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<NearBox*>(args->userPtr);
  if (q->bbox_test) {
    const Triangle& t = (*q->tris)[args->primID];
    for (int k = 0; k < 3; ++k)
      if (std::max({t[0][k], t[1][k], t[2][k]}) < q->lo[k] || std::min({t[0][k], t[1][k], t[2][k]}) > q->hi[k])
        return false;  // its bounding box misses the box: not a candidate
  }
  q->out->push_back(args->primID);
  if (q->out->size() <= q->max) return false;  // the query ball is not changed
  args->query->radius = 0;  // more than max: shrink the ball to its centre, ending the search
  return true;
}

// Closest-hit filter: only the excluded primitive is rejected.
struct HitContext {
  RTCIntersectContext ctx;
  unsigned exclude;
};

void intersect_filter(const RTCFilterFunctionNArguments* args) {
  const auto* q = reinterpret_cast<const HitContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i)
    if (args->valid[i] == -1 && RTCHitN_primID(args->hit, args->N, i) == q->exclude) args->valid[i] = 0;
}

void error_callback(void* user, RTCError code, const char* str) {
  auto* last = static_cast<std::string*>(user);
  *last = "Embree error " + std::to_string(int(code)) + ": " + (str ? str : "");
}

}  // namespace

struct EmbreeScene::Impl {
  std::vector<Triangle> tris;
  Vec3 offset{0, 0, 0};
  std::string last_error;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  void check(const char* what) const {
    if (!last_error.empty()) throw std::runtime_error(std::string(what) + ": " + last_error);
  }

  RTCRay ray(const Vec3& v, const Vec3& p) const {
    RTCRay r;
    const Vec3 d = p - v;
    r.org_x = float(v[0] - offset[0] - kWiden * d[0]);
    r.org_y = float(v[1] - offset[1] - kWiden * d[1]);
    r.org_z = float(v[2] - offset[2] - kWiden * d[2]);
    r.dir_x = float(d[0]);
    r.dir_y = float(d[1]);
    r.dir_z = float(d[2]);
    r.tnear = 0.0f;
    r.tfar = float(1 + 2 * kWiden);
    r.time = 0.0f;
    r.mask = 0xFFFFFFFFu;
    r.id = 0;
    r.flags = 0;
    return r;
  }
};

EmbreeScene::EmbreeScene(const std::vector<Triangle>& triangles) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.tris = triangles;
  if (m.tris.size() >= std::size_t(std::numeric_limits<unsigned>::max()))
    throw std::runtime_error("Embree: too many triangles");
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto& t : m.tris)
    for (const auto& p : t)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  if (!m.tris.empty())
    for (int k = 0; k < 3; ++k) m.offset[k] = 0.5 * (lo[k] + hi[k]);
  m.device = rtcNewDevice(nullptr);
  if (!m.device) throw std::runtime_error("Embree: cannot create a device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(m.device, error_callback, &m.last_error);
  m.scene = rtcNewScene(m.device);
  rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION | RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  const std::size_t n = m.tris.size();
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), 3 * std::max<std::size_t>(n, 1)));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), std::max<std::size_t>(n, 1)));
  m.check("Embree: geometry buffers");
  for (std::size_t t = 0; t < n; ++t)
    for (int v = 0; v < 3; ++v) {
      for (int k = 0; k < 3; ++k) vb[9 * t + 3 * v + k] = float(m.tris[t][v][k] - m.offset[k]);
      ib[3 * t + v] = unsigned(3 * t + v);
    }
  if (n == 0) {  // an empty scene: one degenerate triangle far away keeps Embree happy
    for (int i = 0; i < 9; ++i) vb[i] = 0;
    ib[0] = 0, ib[1] = 1, ib[2] = 2;
  }
  rtcCommitGeometry(g);
  rtcAttachGeometry(m.scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(m.scene);
  m.check("Embree: scene build");
}

EmbreeScene::~EmbreeScene() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

std::vector<std::size_t> EmbreeScene::triangles_near_box(const Vec3& lo, const Vec3& hi, std::size_t max_count) const {
  return near_box(lo, hi, false, max_count);
}

std::vector<std::size_t> EmbreeScene::box_candidates(const Vec3& lo, const Vec3& hi, std::size_t max_count) const {
  return near_box(lo, hi, true, max_count);
}

std::vector<std::size_t> EmbreeScene::near_box(const Vec3& lo, const Vec3& hi, bool bbox_test, std::size_t max_count) const {
  std::vector<std::size_t> out;
  if (impl_->tris.empty()) return out;
  RTCPointQuery q;
  const Vec3 c = 0.5 * (lo + hi) - impl_->offset, d = hi - lo;
  double far = 0;  // float rounding of the shifted scene: a margin of a few ulps of its extent
  for (int k = 0; k < 3; ++k) far = std::max({far, std::fabs(c[k]) + 0.5 * std::fabs(d[k])});
  q.x = float(c[0]);
  q.y = float(c[1]);
  q.z = float(c[2]);
  q.time = 0;
  q.radius = float(0.5 * std::sqrt(dot(d, d)) * (1 + 1e-5) + 1e-5 * far + 1e-30);
  // the ball's margin on the box as well, for the bounding-box test in double, and more than
  // the callers' own rejection slack (2^-40 relative to the coordinates, closed_form.cpp)
  double mag = 0;
  for (int k = 0; k < 3; ++k) mag = std::max({mag, std::fabs(lo[k]), std::fabs(hi[k])});
  const double margin = 1e-5 * (std::sqrt(dot(d, d)) + far) + 0x1p-37 * mag + 1e-30;
  NearBox nb{&out, &impl_->tris, bbox_test, lo - Vec3{margin, margin, margin}, hi + Vec3{margin, margin, margin},
             max_count};
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(impl_->scene, &q, &ctx, collect_primitive, &nb);
  if (out.size() > max_count) return std::vector<std::size_t>(max_count + 1, kNone);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::size_t EmbreeScene::size() const { return impl_->tris.size(); }

bool EmbreeScene::visible(const Vec3& v, const Vec3& p, std::size_t exclude) const {
  QueryContext q;
  rtcInitIntersectContext(&q.ctx);
  q.ctx.filter = occlusion_filter;
  q.tris = &impl_->tris;
  q.v = &v;
  q.p = &p;
  q.exclude = exclude == kNone ? std::numeric_limits<unsigned>::max() : unsigned(exclude);
  RTCRay r = impl_->ray(v, p);
  rtcOccluded1(impl_->scene, &q.ctx, &r);
  return !(r.tfar < 0);  // Embree sets tfar = -inf on an accepted hit
}

EmbreeScene::Hit EmbreeScene::intersect(const Vec3& o, const Vec3& d, std::size_t exclude, double tnear) const {
  HitContext q;
  rtcInitIntersectContext(&q.ctx);
  q.ctx.filter = intersect_filter;
  q.exclude = exclude == kNone ? std::numeric_limits<unsigned>::max() : unsigned(exclude);
  RTCRayHit rh;
  const Vec3& off = impl_->offset;
  rh.ray.org_x = float(o[0] - off[0]);
  rh.ray.org_y = float(o[1] - off[1]);
  rh.ray.org_z = float(o[2] - off[2]);
  rh.ray.dir_x = float(d[0]);
  rh.ray.dir_y = float(d[1]);
  rh.ray.dir_z = float(d[2]);
  rh.ray.tnear = float(tnear);
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &q.ctx, &rh);
  Hit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.tri = rh.hit.primID;
  const Triangle& T = impl_->tris[h.tri];
  const Vec3 n = cross(T[1] - T[0], T[2] - T[0]);
  const double dn = dot(n, d);
  h.t = dn != 0 ? dot(n, T[0] - o) / dn : double(rh.ray.tfar);
  if (!(h.t > 0)) h.t = double(rh.ray.tfar);
  h.p = o + h.t * d;
  return h;
}

bool EmbreeScene::occluded_raw(const Vec3& v, const Vec3& p) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r = impl_->ray(v, p);
  rtcOccluded1(impl_->scene, &ctx, &r);
  return r.tfar < 0;
}

}  // namespace vkd::fast
