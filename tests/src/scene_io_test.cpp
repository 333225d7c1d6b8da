#include "vkd/scene.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "vkd/case.h"
#include "vkd/error.h"

using namespace vkd;

namespace {
std::string write_tmp(const std::string& name, const std::string& text) {
  std::string p = std::string("/tmp/vkd_test_") + name;
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST_CASE("OBJ: polygons are fan-triangulated, doubles taken exactly, duplicates counted", "[scene_io]") {
  auto p = write_tmp("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.1 0.2 0.30000000000000004\n"
                             "f 1 2 3 4\nf 1 2 3\nf 1/1/1 2//3 5\nf 1 1 2\n");
  Scene s = load_mesh(p);
  REQUIRE(s.stats.faces == 4);
  REQUIRE(s.triangles.size() == 5);
  REQUIRE(s.triangles[1][2] == Vec3{0, 1, 0});  // fan from the first vertex: (1,3,4)
  REQUIRE(s.triangles[3][2][2] == 0.30000000000000004);
  REQUIRE(s.stats.duplicated == 1);
  REQUIRE(s.stats.degenerate == 1);
}

TEST_CASE("OBJ: duplicates are counted whatever their vertex order, against a set of sorted vertex triples", "[scene_io]") {
  std::mt19937 g(18);
  for (int trial = 0; trial < 20; ++trial) {
    // A few vertices (some equal in two coordinates), many faces over them: repeats in every order.
    std::ostringstream obj;
    const int nv = 6 + trial % 5;
    for (int v = 0; v < nv; ++v) obj << "v " << v % 3 << ' ' << (v * 7) % 5 << ' ' << v / 2 << '\n';
    std::set<std::array<int, 3>> distinct;
    int faces = 0;
    for (int f = 0; f < 60; ++f) {
      std::array<int, 3> t{int(g() % nv), int(g() % nv), int(g() % nv)};
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
      obj << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
      ++faces;
      std::sort(t.begin(), t.end());  // distinct vertex indices here are distinct points
      distinct.insert(t);
    }
    CAPTURE(trial, obj.str());
    const Scene s = load_mesh(write_tmp("dup.obj", obj.str()));
    REQUIRE(s.triangles.size() == std::size_t(faces));
    REQUIRE(s.stats.duplicated == std::size_t(faces) - distinct.size());
  }
}

TEST_CASE("OBJ: bad input names the file and line", "[scene_io]") {
  auto expect = [](const std::string& text, const std::string& needle) {
    auto p = write_tmp("bad.obj", text);
    try {
      load_mesh(p);
      FAIL("no error for " << text);
    } catch (const InputError& e) {
      CAPTURE(e.what());
      REQUIRE(std::string(e.what()).find(needle) != std::string::npos);
    }
  };
  expect("v 0 0 0\nv 1 0 x\n", "bad.obj:2:");
  expect("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "bad.obj:4:");
  expect("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "bad.obj:4:");
  expect("v 0 0 0\nv 1 0 0\nf 1 2\n", "bad.obj:3:");
  expect("v 0 0 nan\n", "bad.obj:1:");
  expect("v 0 0 inf\n", "bad.obj:1:");
  expect("v 0 0 0\n", "empty scene");
}

TEST_CASE("the public Cornell box loads every face", "[scene_io]") {
  std::string path = std::string(VKD_SHARED_DIR) + "/scenes/CornellBox-Original.obj";
  if (!std::ifstream(path)) {
    WARN("skipped: " << path << " not found");
    return;
  }
  Scene s = load_mesh(path);
  REQUIRE(s.stats.faces == 18);
  REQUIRE(s.triangles.size() == 36);
}

TEST_CASE("case files: bad values are rejected with the key path", "[case_io]") {
  auto expect = [](const std::string& text, const std::string& needle) {
    auto p = write_tmp("case.json", text);
    try {
      load_case(p);
      FAIL("no error for " << text);
    } catch (const InputError& e) {
      CAPTURE(e.what());
      REQUIRE(std::string(e.what()).find(needle) != std::string::npos);
    }
  };
  const std::string tri = R"({"triangles": [[[0,0,0],[1,0,0],[0,1,0]]]})";
  expect(R"({"scene": )" + tri + R"(, "kernel": {"h": 0}, "queries": [{"x": [0,0,0]}]})", "kernel.h");
  expect(R"({"scene": )" + tri + R"(, "kernel": {"h": -1}, "queries": [{"x": [0,0,0]}]})", "kernel.h");
  expect(R"({"scene": )" + tri + R"(, "kernel": {"h": 1}, "queries": [{}]})", "query without x");
  expect(R"({"scene": {"triangles": []}, "kernel": {"h": 1}, "queries": [{"x": [0,0,0]}]})", "empty scene");
  expect(R"({"scene": )" + tri + R"(, "kernel": {"h": 1}, "queries": [{"x": [0,0,0], "ancestors": [[0,0,1]]}]})",
         "observer");
  expect("{\n\"scene\": \n", "case.json:2:");
  expect(R"({"scene": )" + tri + R"(, "kernel": {"h": 1e999}, "queries": [{"x": [0,0,0]}]})", "case.json:1: malformed JSON");
}
