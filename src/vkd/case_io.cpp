#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "vkd/case.h"
#include "vkd/error.h"
#include "vkd/json_lines.h"

namespace vkd {

namespace {

using nlohmann::json;

struct Reader {
  std::string file;
  std::vector<std::string>* warnings;
  const std::string* text;  ///< the file's text, for the line of a key path

  [[noreturn]] void fail(const std::string& where, const std::string& msg) const {
    throw json_error(file, *text, where, msg);
  }
  void known(const json& obj, const std::string& where, std::set<std::string> keys) const {
    for (auto it = obj.begin(); it != obj.end(); ++it)
      if (!keys.count(it.key())) warnings->push_back(file + ": " + where + ": unknown key '" + it.key() + "' ignored");
  }
  double number(const json& v, const std::string& where) const {
    if (!v.is_number()) fail(where, "expected a number");
    double d = v.get<double>();
    if (!std::isfinite(d)) fail(where, "number is not finite");
    return d;
  }
  Vec3 point(const json& v, const std::string& where) const {
    if (!v.is_array() || v.size() != 3) fail(where, "expected [x, y, z]");
    return {number(v[0], where + "[0]"), number(v[1], where + "[1]"), number(v[2], where + "[2]")};
  }
};

/// A rational "p/q" or "p" with decimal integers, q > 0 (what mpq_class reads).
bool is_rational(const std::string& s) {
  std::size_t i = 0, n = s.size();
  if (i < n && s[i] == '-') ++i;
  std::size_t d0 = i;
  while (i < n && std::isdigit((unsigned char)s[i])) ++i;
  if (i == d0) return false;
  if (i == n) return true;
  if (s[i++] != '/') return false;
  std::size_t d1 = i;
  bool nonzero = false;
  while (i < n && std::isdigit((unsigned char)s[i])) nonzero |= s[i++] != '0';
  return i == n && i > d1 && nonzero;
}

/// "expect": {"full": V, "observer": V, "ancestors": [V or null, ...]}; V is "p/q" or [["p/q", "r"], ...].
void read_expect(const Reader& r, const json& e, const std::string& w, Query& qu) {
  if (!e.is_object()) r.fail(w, "expected an object {\"full\", \"observer\", \"ancestors\"}");
  r.known(e, w, {"full", "observer", "ancestors"});
  auto value = [&](const json& v, const std::string& where, const std::string& factor, int index) {
    if (v.is_null()) return;
    Expectation x{factor, index, {}};
    if (v.is_string()) {
      x.terms.push_back({v.get<std::string>(), "1"});
    } else if (v.is_array()) {
      for (std::size_t t = 0; t < v.size(); ++t)
        if (v[t].is_array() && v[t].size() == 2 && v[t][0].is_string() && v[t][1].is_string())
          x.terms.push_back({v[t][0].get<std::string>(), v[t][1].get<std::string>()});
        else
          r.fail(where + "[" + std::to_string(t) + "]", "expected [\"p/q\", \"radicand p/q\"]");
    } else {
      r.fail(where, "expected \"p/q\" or [[\"p/q\", \"r\"], ...]");
    }
    for (const auto& [c, rad] : x.terms)
      if (!is_rational(c) || !is_rational(rad) || rad[0] == '-') r.fail(where, "malformed rational '" + c + "' or radicand '" + rad + "'");
    qu.expect.push_back(std::move(x));
  };
  if (e.contains("full")) value(e["full"], w + ".full", "full", -1);
  if (e.contains("observer")) value(e["observer"], w + ".observer", "observer", -1);
  if (e.contains("ancestors")) {
    if (!e["ancestors"].is_array()) r.fail(w + ".ancestors", "expected an array");
    for (std::size_t a = 0; a < e["ancestors"].size(); ++a)
      value(e["ancestors"][a], w + ".ancestors[" + std::to_string(a) + "]", "ancestors", int(a));
  }
}

}  // namespace

Case load_case(const std::string& path, bool need_queries) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error(path, 0, "cannot open case file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_case(ss.str(), path, need_queries);
}

Case parse_case(const std::string& text, const std::string& path, bool need_queries) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // a syntax error by its byte, an overflow (1e999) by its token
    throw json_syntax_error(path, text, e);
  }
  Case c;
  c.path = path;
  Reader r{path, &c.warnings, &text};
  if (!j.is_object()) r.fail("case", "expected a JSON object");
  r.known(j, "case", {"scene", "kernel", "observer", "queries", "lights", "materials", "camera", "name", "note"});

  if (j.contains("note") && j["note"].is_string()) c.note = j["note"].get<std::string>();

  // scene
  if (!j.contains("scene") || !j["scene"].is_object()) r.fail("scene", "missing (an object with \"triangles\" or \"file\")");
  const json& js = j["scene"];
  r.known(js, "scene", {"triangles", "file"});
  if (js.contains("file")) {
    if (!js["file"].is_string()) r.fail("scene.file", "expected a path");
    std::filesystem::path mp = js["file"].get<std::string>();
    if (mp.is_relative()) mp = std::filesystem::path(path).parent_path() / mp;
    c.scene = load_mesh(mp.string());
  } else if (js.contains("triangles")) {
    const json& jt = js["triangles"];
    if (!jt.is_array()) r.fail("scene.triangles", "expected an array of triangles");
    if (jt.size() > max_scene_triangles())
      r.fail("scene.triangles", std::to_string(jt.size()) + " triangles exceed the limit of " +
                                    std::to_string(max_scene_triangles()) + " (VKD_MAX_TRIANGLES)");
    for (std::size_t t = 0; t < jt.size(); ++t) {
      std::string w = "scene.triangles[" + std::to_string(t) + "]";
      if (!jt[t].is_array() || jt[t].size() != 3) r.fail(w, "expected three vertices [[x,y,z],[x,y,z],[x,y,z]]");
      c.scene.triangles.push_back({r.point(jt[t][0], w + "[0]"), r.point(jt[t][1], w + "[1]"), r.point(jt[t][2], w + "[2]")});
    }
    c.scene.stats.faces = c.scene.triangles.size();
    analyze_scene(c.scene, path + ": scene");
  } else {
    r.fail("scene", "needs \"triangles\" or \"file\"");
  }
  if (c.scene.triangles.empty()) r.fail("scene", "empty scene: no triangles");
  for (auto& w : c.scene.warnings) c.warnings.push_back(w);

  // kernel
  if (!j.contains("kernel") || !j["kernel"].is_object()) r.fail("kernel", "missing (an object with \"h\")");
  const json& jk = j["kernel"];
  r.known(jk, "kernel", {"h"});
  if (!jk.contains("h")) r.fail("kernel.h", "missing");
  if (jk["h"].is_array()) {
    if (jk["h"].size() != 3) r.fail("kernel.h", "expected one number or [hx, hy, hz]");
    c.kernel.h = r.point(jk["h"], "kernel.h");
  } else {
    double h = r.number(jk["h"], "kernel.h");
    c.kernel.h = {h, h, h};
  }
  for (int m = 0; m < 3; ++m)
    if (!(c.kernel.h[m] > 0)) r.fail("kernel.h", "half-widths must be > 0");

  if (j.contains("observer") && !j["observer"].is_null()) c.observer = r.point(j["observer"], "observer");

  // queries
  if (!need_queries && !j.contains("queries")) return c;
  if (!j.contains("queries") || !j["queries"].is_array()) r.fail("queries", "missing (an array of {\"x\": [x,y,z]})");
  const json& jq = j["queries"];
  for (std::size_t q = 0; q < jq.size(); ++q) {
    std::string w = "queries[" + std::to_string(q) + "]";
    const json& o = jq[q];
    if (!o.is_object()) r.fail(w, "expected an object");
    r.known(o, w, {"x", "ancestors", "photons", "note", "expect"});
    if (!o.contains("x")) r.fail(w, "query without x");
    Query qu;
    qu.x = r.point(o["x"], w + ".x");
    if (o.contains("ancestors")) {
      if (!o["ancestors"].is_array()) r.fail(w + ".ancestors", "expected an array of points");
      for (std::size_t a = 0; a < o["ancestors"].size(); ++a)
        qu.ancestors.push_back(r.point(o["ancestors"][a], w + ".ancestors[" + std::to_string(a) + "]"));
    }
    if (o.contains("photons")) {
      if (!o["photons"].is_array()) r.fail(w + ".photons", "expected an array of {\"p\", \"ancestor\"}");
      for (std::size_t a = 0; a < o["photons"].size(); ++a) {
        std::string wp = w + ".photons[" + std::to_string(a) + "]";
        const json& ph = o["photons"][a];
        if (!ph.is_object() || !ph.contains("p") || !ph.contains("ancestor")) r.fail(wp, "expected {\"p\": [..], \"ancestor\": [..]}");
        r.known(ph, wp, {"p", "ancestor", "power", "tri"});
        qu.photons.push_back({r.point(ph["p"], wp + ".p"), r.point(ph["ancestor"], wp + ".ancestor")});
      }
    }
    if (o.contains("expect")) read_expect(r, o["expect"], w + ".expect", qu);
    for (const auto& e : qu.expect) {
      if (e.factor != "full" && !c.observer) r.fail(w + ".expect", "an expected " + e.factor + " factor needs an observer");
      if (e.index >= int(qu.ancestors.size())) r.fail(w + ".expect.ancestors", "more expected values than ancestors");
    }
    if ((!qu.ancestors.empty() || !qu.photons.empty()) && !c.observer)
      r.fail(w, "ancestors and photons need an observer (\"observer\": [x, y, z])");
    c.queries.push_back(std::move(qu));
  }
  if (c.queries.empty() && need_queries) r.fail("queries", "no queries");
  return c;
}

}  // namespace vkd
