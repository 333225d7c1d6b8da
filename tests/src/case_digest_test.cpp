#include "vkd/case_digest.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>

#include "vkd/case.h"

using namespace vkd;

namespace {

const char* kInline = R"({"scene": {"triangles": [[[0,0,0],[1,0,0],[0,1,0]], [[1,0,0],[1,1,0],[0,1,0]]]},
 "kernel": {"h": 0.5}, "observer": [0.2, 0.3, 1],
 "queries": [{"x": [0.5, 0.5, 0], "ancestors": [[0.1, 0.2, 2]],
              "photons": [{"p": [0.4, 0.5, 0], "ancestor": [0.1, 0.2, 2]}]},
             {"x": [0.25, 0.25, 0]}]})";

Case inline_case() { return parse_case(kInline, "/tmp/vkd_test_digest.json"); }

}  // namespace

TEST_CASE("case_digest: sha256 of the content, not of the file") {
  const Case a = inline_case();
  const std::string d = case_digest(a);
  REQUIRE(d.size() == 7 + 64);
  CHECK(d.rfind("sha256:", 0) == 0);
  CHECK(d.find_first_not_of("0123456789abcdef", 7) == std::string::npos);
  CHECK(case_digest(a) == d);  // deterministic

  // The same triangles from an OBJ file, another case path and a note: the same digest.
  const std::string obj = "/tmp/vkd_test_digest.obj";
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
  std::string text = kInline;
  text.replace(text.find("{\"triangles\""), text.find("]]]}") + 4 - text.find("{\"triangles\""),
               "{\"file\": \"vkd_test_digest.obj\"}");
  text.insert(1, "\"note\": \"from a file\", ");
  Case b = parse_case(text, "/tmp/vkd_test_digest_other.json");
  REQUIRE(b.scene.triangles.size() == 2);
  CAPTURE(text);
  CHECK(case_digest(b) == d);
}

TEST_CASE("case_digest: any change of what determines the factors changes it") {
  const std::string d = case_digest(inline_case());
  Case c = inline_case();
  SECTION("one vertex moved by one ulp") {
    c.scene.triangles[1][2][0] = std::nextafter(c.scene.triangles[1][2][0], 1.0);
  }
  SECTION("-0.0 for 0.0") { c.scene.triangles[0][0][2] = -0.0; }
  SECTION("triangles swapped") { std::swap(c.scene.triangles[0], c.scene.triangles[1]); }
  SECTION("another h") { c.kernel.h[2] = 0.25; }
  SECTION("no observer") { c.observer.reset(); }
  SECTION("observer moved") { (*c.observer)[1] = std::nextafter((*c.observer)[1], 0.0); }
  SECTION("a query removed") { c.queries.pop_back(); }
  SECTION("queries swapped") { std::swap(c.queries[0], c.queries[1]); }
  SECTION("an ancestor removed") { c.queries[0].ancestors.clear(); }
  SECTION("an ancestor moved") { c.queries[0].ancestors[0][2] = 2.5; }
  SECTION("a photon moved") { c.queries[0].photons[0].p[0] = 0.41; }
  SECTION("an ancestor moved into the next query") {  // the stream parses one way only
    c.queries[1].ancestors.push_back(c.queries[0].ancestors[0]);
    c.queries[0].ancestors.clear();
  }
  CHECK(case_digest(c) != d);
}

TEST_CASE("sha256_digest: the FIPS 180-2 test vectors") {
  CHECK(sha256_digest("abc") == "sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha256_digest("") == "sha256:e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}
