// Mesh input. OBJ is read by vkd's own line reader: OpenMesh's OBJ reader neither reports line
// numbers nor keeps faces with repeated vertices, and a scene is a soup in which every face counts.
// ASCII OFF is read by vkd as well (mesh_check.h: OpenMesh loses the faces after a '#' comment).
// PLY, STL and binary OFF are checked line by line (ASCII) or element by element (binary) first,
// so that errors name the line, then read by OpenMesh with double-precision traits; faces it
// refuses as non-manifold are re-added by its importer with duplicated vertices (counted here), and
// the face count is checked against the file's own count so that no face is ever dropped silently.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cstdint>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include <gmpxx.h>

#include "vkd/error.h"
#include "vkd/mesh_check.h"
#include "vkd/parse_number.h"
#include "vkd/scene.h"

namespace vkd {

namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

std::string lower_ext(const std::string& path) {
  auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}


void fan(Scene& s, const std::vector<Vec3>& poly, const std::string& path, long line) {
  const std::size_t limit = max_scene_triangles();
  if (s.triangles.size() + (poly.size() - 2) > limit)
    throw input_error(path, line, "the scene has more than " + std::to_string(limit) +
                                      " triangles, the limit (set VKD_MAX_TRIANGLES to raise it; about 200 bytes per triangle)");
  for (std::size_t t = 1; t + 1 < poly.size(); ++t) s.triangles.push_back({poly[0], poly[t], poly[t + 1]});
}

// Splits a line into whitespace-separated tokens (views into the line).
void tokens(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0, n = line.size();
  while (i < n) {
    while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < n && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
}

Scene load_obj(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error(path, 0, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  Scene s;
  std::vector<Vec3> verts;
  std::vector<Vec3> poly;
  std::vector<std::string_view> tok;
  long lineno = 0;
  std::set<std::string> ignored;
  std::string group;  // the current `g` (or `usemtl` when no `g` was seen) name, for materials
  bool seen_g = false;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++lineno;
    auto hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    tokens(line, tok);
    if (tok.empty()) continue;
    const std::string_view kw = tok[0];
    if (kw == "v") {
      if (tok.size() < 4) throw input_error(path, lineno, "vertex needs three coordinates");
      Vec3 p;
      for (int m = 0; m < 3; ++m) {
        std::string t(tok[std::size_t(m) + 1]);
        if (!parse_number(t, p[m])) throw input_error(path, lineno, "malformed number '" + t + "'");
        if (!std::isfinite(p[m])) throw input_error(path, lineno, "coordinate is not finite: '" + t + "'");
      }
      verts.push_back(p);
    } else if (kw == "f") {
      poly.clear();
      for (std::size_t k = 1; k < tok.size(); ++k) {
        std::string_view idx = tok[k].substr(0, tok[k].find('/'));
        long v = 0;
        auto r = std::from_chars(idx.data(), idx.data() + idx.size(), v);
        if (idx.empty() || r.ec != std::errc() || r.ptr != idx.data() + idx.size())
          throw input_error(path, lineno, "malformed face index '" + std::string(tok[k]) + "'");
        if (v == 0) throw input_error(path, lineno, "face index 0 (OBJ indices start at 1)");
        long n = long(verts.size());
        long kk = v > 0 ? v - 1 : n + v;
        if (kk < 0 || kk >= n)
          throw input_error(path, lineno, "face index " + std::to_string(v) + " out of range (" +
                                              std::to_string(n) + " vertices so far)");
        poly.push_back(verts[std::size_t(kk)]);
      }
      if (poly.size() < 3) throw input_error(path, lineno, "face with fewer than three vertices");
      ++s.stats.faces;
      fan(s, poly, path, lineno);
      s.groups.resize(s.triangles.size(), group);
    } else if (kw == "g" || (kw == "usemtl" && !seen_g)) {
      if (kw == "g") seen_g = true;
      group = tok.size() > 1 ? std::string(tok[1]) : std::string();
    } else if (kw == "vt" || kw == "vn" || kw == "o" || kw == "s" || kw == "usemtl" || kw == "mtllib" ||
               kw == "vp") {
      // not geometry
    } else {
      ignored.insert(std::string(kw));
    }
  }
  for (const auto& k : ignored) s.warnings.push_back(path + ": ignored OBJ statements '" + k + "'");
  return s;
}

// The number of faces the file itself declares, to prove that OpenMesh dropped none (-1: unknown).
long declared_faces(const std::string& path, const std::string& ext) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return -1;
  if (ext == "off") {
    std::string tok;
    in >> tok;  // OFF
    long nv, nf;
    if (!(in >> nv >> nf)) return -1;
    return nf;
  }
  if (ext == "ply") {
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string a, b;
      long n;
      if (ls >> a >> b >> n && a == "element" && b == "face") return n;
      if (line.rfind("end_header", 0) == 0) break;
    }
    return -1;
  }
  if (ext == "stl") {
    char head[80];
    in.read(head, 80);
    std::string h(head, 5);
    uint32_t n = 0;
    in.read(reinterpret_cast<char*>(&n), 4);
    in.seekg(0, std::ios::end);
    std::streamoff size = in.tellg();
    if (size == std::streamoff(84 + 50 * std::streamoff(n))) return long(n);
    in.clear();
    in.seekg(0);
    long facets = 0;
    std::string tok;
    while (in >> tok)
      if (tok == "facet") ++facets;
    return facets;
  }
  return -1;
}

// ASCII OFF by vkd's own reader (mesh_check.h); false for the variants left to OpenMesh.
bool load_ascii_off(const std::string& path, Scene& s) {
  std::vector<std::vector<Vec3>> faces;
  std::vector<long> lines;
  if (!read_ascii_off(path, faces, lines)) return false;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    ++s.stats.faces;
    fan(s, faces[f], path, lines[f]);
  }
  return true;
}

Scene load_openmesh(const std::string& path, const std::string& ext) {
  {
    std::ifstream probe(path);
    if (!probe) throw input_error(path, 0, "cannot open file");
  }
  check_mesh_file(path, ext);  // bad rows by line, before OpenMesh (which names none)
  // OpenMesh logs its own complaints on stderr; vkd reports one line itself (below)
  omerr().disable();
  omlog().disable();
  omout().disable();
  PolyMesh mesh;
  mesh.request_vertex_status();
  mesh.request_face_status();
  mesh.request_edge_status();
  OpenMesh::IO::Options opt;
  if (!OpenMesh::IO::read_mesh(mesh, path, opt)) throw input_error(path, 0, "OpenMesh could not read the mesh");
  Scene s;
  for (auto f : mesh.faces()) {
    std::vector<Vec3> poly;
    for (auto v : mesh.fv_range(f)) {
      auto p = mesh.point(v);
      Vec3 q{p[0], p[1], p[2]};
      if (!finite(q)) throw input_error(path, 0, "a vertex coordinate is not finite");
      poly.push_back(q);
    }
    if (poly.size() < 3) throw input_error(path, 0, "face with fewer than three vertices");
    if (mesh.status(f).fixed_nonmanifold()) ++s.stats.recovered_nonmanifold;
    ++s.stats.faces;
    fan(s, poly, path, 0);
  }
  long want = declared_faces(path, ext);
  if (want >= 0 && long(s.stats.faces) != want)
    throw input_error(path, 0, "the file declares " + std::to_string(want) + " faces but OpenMesh kept " +
                                   std::to_string(s.stats.faces) +
                                   " (faces with repeated or invalid vertices?); vkd never drops a face: "
                                   "convert the mesh to OBJ");
  if (s.stats.recovered_nonmanifold)
    s.warnings.push_back(path + ": " + std::to_string(s.stats.recovered_nonmanifold) +
                         " non-manifold faces recovered with duplicated vertices");
  return s;
}

}  // namespace

std::size_t max_scene_triangles() {
  const char* env = std::getenv("VKD_MAX_TRIANGLES");
  if (!env || !*env) return kDefaultMaxTriangles;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(env, &end, 10);
  if (errno || *end || v == 0 || env[0] == '-')
    throw InputError(std::string("VKD_MAX_TRIANGLES='") + env + "' is not a positive integer");
  return std::size_t(v);
}

void analyze_scene(Scene& s, const std::string& what) {
  s.stats.degenerate = s.stats.duplicated = 0;
  const std::size_t n = s.triangles.size();
  for (const Triangle& t : s.triangles) {
    // Filter: N computed in double is certainly non-zero when a component exceeds a bound on its
    // rounding error (differences of magnitude <= 2M, each rounded, then two products and a
    // difference); only the rest is decided with rationals.
    double M = 0;
    for (const auto& p : t)
      for (double c : p) M = std::max(M, std::fabs(c));
    Vec3 e1 = t[1] - t[0], e2 = t[2] - t[0];
    Vec3 nd = cross(e1, e2);
    const double bound = 64 * 0x1p-52 * (4 * M * M);
    if (std::isfinite(bound) && bound > 0x1p-1000 &&
        (std::fabs(nd[0]) > bound || std::fabs(nd[1]) > bound || std::fabs(nd[2]) > bound))
      continue;
    mpq_class q1[3], q2[3];
    for (int m = 0; m < 3; ++m) {
      q1[m] = mpq_class(t[1][m]) - mpq_class(t[0][m]);
      q2[m] = mpq_class(t[2][m]) - mpq_class(t[0][m]);
    }
    mpq_class n0 = q1[1] * q2[2] - q1[2] * q2[1], n1 = q1[2] * q2[0] - q1[0] * q2[2],
              n2 = q1[0] * q2[1] - q1[1] * q2[0];
    if (n0 == 0 && n1 == 0 && n2 == 0) ++s.stats.degenerate;
  }
  // Duplicates (same vertex set): sort triangle indices by their sorted vertices, count equal
  // neighbours. Each triangle's vertex order is found once (one byte per triangle: the first,
  // second and third smallest vertex, two bits each), so that a comparison sorts nothing (9 bytes
  // per triangle rather than a map of keys).
  std::vector<std::uint8_t> order(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Triangle& t = s.triangles[i];
    std::array<std::uint8_t, 3> o{0, 1, 2};
    std::sort(o.begin(), o.end(), [&](std::uint8_t a, std::uint8_t b) { return t[a] < t[b]; });
    order[i] = std::uint8_t(o[0] | o[1] << 2 | o[2] << 4);
  }
  auto vertex = [&](std::size_t i, int k) -> const Vec3& { return s.triangles[i][(order[i] >> (2 * k)) & 3]; };
  auto less = [&](std::size_t a, std::size_t b) {
    for (int k = 0; k < 3; ++k) {
      if (vertex(a, k) < vertex(b, k)) return true;
      if (vertex(b, k) < vertex(a, k)) return false;
    }
    return false;
  };
  std::vector<std::size_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), less);
  for (std::size_t i = 1; i < n; ++i)
    if (!less(idx[i - 1], idx[i])) ++s.stats.duplicated;  // sorted: not less means equal
  if (s.stats.degenerate)
    s.warnings.push_back(what + ": " + std::to_string(s.stats.degenerate) + " degenerate (zero-area) triangles");
  if (s.stats.duplicated)
    s.warnings.push_back(what + ": " + std::to_string(s.stats.duplicated) + " duplicated triangles");
}

Scene load_mesh(const std::string& path) {
  std::string ext = lower_ext(path);
  Scene s;
  if (ext == "obj")
    s = load_obj(path);
  else if (ext == "off" || ext == "ply" || ext == "stl") {
    if (!(ext == "off" && load_ascii_off(path, s))) s = load_openmesh(path, ext);
  }
  else
    throw input_error(path, 0, "unknown mesh format '." + ext + "' (OBJ, OFF, PLY or STL)");
  if (s.triangles.empty()) throw input_error(path, 0, "empty scene: no faces");
  analyze_scene(s, path);
  return s;
}

}  // namespace vkd
