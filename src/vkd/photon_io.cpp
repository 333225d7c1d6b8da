#include "vkd/photon_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>

#include "vkd/error.h"
#include "vkd/json_lines.h"
#include "vkd/parse_number.h"

namespace vkd {

namespace {

bool parse_double(const std::string& tok, double& v) { return parse_number(tok, v, true) && std::isfinite(v); }

bool parse_index(const std::string& tok, std::size_t& v) { return parse_number(tok, v, true); }

std::vector<Photon> load_csv(const std::string& path, std::size_t ntri) {
  std::ifstream in(path);
  if (!in) throw input_error(path, 0, "cannot open photon file");
  std::string line;
  long lineno = 1;
  if (!std::getline(in, line)) throw input_error(path, 1, "empty photon file (header px,py,pz,ax,ay,az,power,tri)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::string header;
  for (char c : line)
    if (c != ' ') header += c;
  if (header != "px,py,pz,ax,ay,az,power,tri")
    throw input_error(path, 1, "header must be px,py,pz,ax,ay,az,power,tri");
  std::vector<Photon> out;
  std::vector<std::string> f;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    f.clear();
    std::size_t s = 0;
    while (true) {
      std::size_t c = line.find(',', s);
      f.push_back(line.substr(s, c == std::string::npos ? std::string::npos : c - s));
      if (c == std::string::npos) break;
      s = c + 1;
    }
    if (f.size() != 8) throw input_error(path, lineno, "expected 8 fields, got " + std::to_string(f.size()));
    Photon p;
    double v[7];
    for (int k = 0; k < 7; ++k)
      if (!parse_double(f[k], v[k])) throw input_error(path, lineno, "malformed or non-finite number '" + f[k] + "'");
    p.p = {v[0], v[1], v[2]};
    p.ancestor = {v[3], v[4], v[5]};
    p.power = v[6];
    if (!parse_index(f[7], p.tri)) throw input_error(path, lineno, "malformed triangle index '" + f[7] + "'");
    if (p.tri >= ntri)
      throw input_error(path, lineno, "triangle index " + std::to_string(p.tri) + " out of range (" + std::to_string(ntri) + " triangles)");
    out.push_back(p);
  }
  return out;
}

std::vector<Photon> load_json(const std::string& path, std::size_t ntri) {
  std::ifstream in(path);
  if (!in) throw input_error(path, 0, "cannot open photon file");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j;
  const std::string text = ss.str();
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw json_syntax_error(path, text, e);
  }
  if (!j.is_object() || !j.contains("photons") || !j["photons"].is_array())
    throw input_error(path, 1, "expected {\"photons\": [...]}");
  std::vector<Photon> out;
  const auto& a = j["photons"];
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string w = "photons[" + std::to_string(i) + "]";
    const auto& o = a[i];
    auto num = [&](const nlohmann::json& v, const std::string& what) {
      if (!v.is_number()) throw json_error(path, text, w + "." + what, "expected a number");
      double d = v.get<double>();
      if (!std::isfinite(d)) throw json_error(path, text, w + "." + what, "not finite");
      return d;
    };
    auto pt = [&](const char* key) {
      if (!o.contains(key) || !o[key].is_array() || o[key].size() != 3)
        throw json_error(path, text, w + "." + key, "expected [x, y, z]");
      return Vec3{num(o[key][0], key), num(o[key][1], key), num(o[key][2], key)};
    };
    if (!o.is_object()) throw json_error(path, text, w, "expected an object");
    Photon p;
    p.p = pt("p");
    p.ancestor = pt("ancestor");
    if (!o.contains("power")) throw json_error(path, text, w, "power: missing");
    p.power = num(o["power"], "power");
    if (!o.contains("tri") || !o["tri"].is_number_unsigned()) throw json_error(path, text, w + ".tri", "expected an index >= 0");
    p.tri = o["tri"].get<std::size_t>();
    if (p.tri >= ntri) throw json_error(path, text, w + ".tri", "out of range (" + std::to_string(ntri) + " triangles)");
    out.push_back(p);
  }
  return out;
}

}  // namespace

std::vector<Photon> load_photons(const std::string& path, std::size_t ntri) {
  auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == "csv") return load_csv(path, ntri);
  if (ext == "json") return load_json(path, ntri);
  throw input_error(path, 0, "photon file must be .csv or .json");
}

}  // namespace vkd
