// Mesh input. OBJ is read by vkd's own line reader: OpenMesh's OBJ reader neither reports line
// numbers nor keeps faces with repeated vertices, and a scene is a soup in which every face counts.
// OFF, PLY and STL go through OpenMesh with double-precision traits; faces it refuses as
// non-manifold are re-added by its importer with duplicated vertices (counted here), and the face
// count is checked against the file's own count so that no face is ever dropped silently.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gmpxx.h>

#include "vkd/error.h"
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

bool parse_double(const std::string& tok, double& v) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') ++b;
  auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e;
}

void fan(Scene& s, const std::vector<Vec3>& poly) {
  for (std::size_t t = 1; t + 1 < poly.size(); ++t) s.triangles.push_back({poly[0], poly[t], poly[t + 1]});
}

Scene load_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw input_error(path, 0, "cannot open file");
  Scene s;
  std::vector<Vec3> verts;
  std::string line;
  long lineno = 0;
  std::set<std::string> ignored;
  std::string group;  // the current `g` (or `usemtl` when no `g` was seen) name, for materials
  bool seen_g = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::string kw;
    if (!(ls >> kw)) continue;
    if (kw == "v") {
      Vec3 p;
      std::string tok;
      for (int m = 0; m < 3; ++m) {
        if (!(ls >> tok)) throw input_error(path, lineno, "vertex needs three coordinates");
        if (!parse_double(tok, p[m])) throw input_error(path, lineno, "malformed number '" + tok + "'");
        if (!std::isfinite(p[m])) throw input_error(path, lineno, "coordinate is not finite: '" + tok + "'");
      }
      verts.push_back(p);
    } else if (kw == "f") {
      std::vector<Vec3> poly;
      std::string tok;
      while (ls >> tok) {
        std::string idx = tok.substr(0, tok.find('/'));
        long v = 0;
        auto r = std::from_chars(idx.data(), idx.data() + idx.size(), v);
        if (r.ec != std::errc() || r.ptr != idx.data() + idx.size() || idx.empty())
          throw input_error(path, lineno, "malformed face index '" + tok + "'");
        if (v == 0) throw input_error(path, lineno, "face index 0 (OBJ indices start at 1)");
        long n = long(verts.size());
        long k = v > 0 ? v - 1 : n + v;
        if (k < 0 || k >= n)
          throw input_error(path, lineno, "face index " + std::to_string(v) + " out of range (" +
                                              std::to_string(n) + " vertices so far)");
        poly.push_back(verts[std::size_t(k)]);
      }
      if (poly.size() < 3) throw input_error(path, lineno, "face with fewer than three vertices");
      ++s.stats.faces;
      fan(s, poly);
      s.groups.resize(s.triangles.size(), group);
    } else if (kw == "g" || (kw == "usemtl" && !seen_g)) {
      if (kw == "g") seen_g = true;
      std::string name;
      group = (ls >> name) ? name : std::string();
    } else if (kw == "vt" || kw == "vn" || kw == "g" || kw == "o" || kw == "s" || kw == "usemtl" ||
               kw == "mtllib" || kw == "vp") {
      // not geometry
    } else {
      ignored.insert(kw);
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

Scene load_openmesh(const std::string& path, const std::string& ext) {
  {
    std::ifstream probe(path);
    if (!probe) throw input_error(path, 0, "cannot open file");
  }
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
    fan(s, poly);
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

void analyze_scene(Scene& s, const std::string& what) {
  std::map<std::array<Vec3, 3>, std::size_t> seen;
  s.stats.degenerate = s.stats.duplicated = 0;
  for (const Triangle& t : s.triangles) {
    mpq_class e1[3], e2[3];
    for (int m = 0; m < 3; ++m) {
      e1[m] = mpq_class(t[1][m]) - mpq_class(t[0][m]);
      e2[m] = mpq_class(t[2][m]) - mpq_class(t[0][m]);
    }
    mpq_class n0 = e1[1] * e2[2] - e1[2] * e2[1], n1 = e1[2] * e2[0] - e1[0] * e2[2],
              n2 = e1[0] * e2[1] - e1[1] * e2[0];
    if (n0 == 0 && n1 == 0 && n2 == 0) ++s.stats.degenerate;
    std::array<Vec3, 3> key = t;
    std::sort(key.begin(), key.end());
    if (seen[key]++ > 0) ++s.stats.duplicated;
  }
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
  else if (ext == "off" || ext == "ply" || ext == "stl")
    s = load_openmesh(path, ext);
  else
    throw input_error(path, 0, "unknown mesh format '." + ext + "' (OBJ, OFF, PLY or STL)");
  if (s.triangles.empty()) throw input_error(path, 0, "empty scene: no faces");
  analyze_scene(s, path);
  return s;
}

}  // namespace vkd
