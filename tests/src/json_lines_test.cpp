// The line of a value in a JSON text by its key path, and the line of vkd's errors about a case
// file's or a photon file's values.
#include "vkd/json_lines.h"

#include <catch2/catch.hpp>

#include <fstream>

#include "vkd/case.h"
#include "vkd/photon_io.h"
#include "vkd/photon_map.h"

using namespace vkd;

TEST_CASE("json_line finds a value by its key path", "[json_lines]") {
  const std::string t =
      "{\n"                                   // 1
      "  \"kernel\": {\"h\": 0.5},\n"         // 2
      "  \"note\": \"a [tricky] \\\"x\\\": {\",\n"  // 3: brackets, quotes and a colon inside a string
      "  \"queries\": [\n"                    // 4
      "    {\"x\": [0, 0, 0]},\n"             // 5
      "    {\n"                               // 6
      "      \"x\": [1,\n"                    // 7
      "              2, 3]\n"                 // 8
      "    }\n"                               // 9
      "  ]\n"                                 // 10
      "}\n";
  CHECK(json_line(t, "") == 1);
  CHECK(json_line(t, "kernel.h") == 2);
  CHECK(json_line(t, "note") == 3);
  CHECK(json_line(t, "queries") == 4);
  CHECK(json_line(t, "queries[0].x") == 5);
  CHECK(json_line(t, "queries[1]") == 6);
  CHECK(json_line(t, "queries[1].x") == 7);
  CHECK(json_line(t, "queries[1].x[1]") == 8);
  CHECK(json_line(t, "case.queries[1].x[2]") == 8);  // a name for the whole file is skipped
  CHECK(json_line(t, "queries[1].ancestors") == 6);  // missing: the deepest value that exists
  CHECK(json_line(t, "queries[5]") == 4);
  CHECK(json_line("{\"a\": [1, 2", "a[1]") == 0);  // not valid JSON
  CHECK(line_at("a\nb\n\n", 5) == 2);                // the end belongs to the last line with text
}

TEST_CASE("case and photon files: value errors name the line", "[json_lines][case_io]") {
  auto write = [](const std::string& name, const std::string& text) {
    std::string p = "/tmp/vkd_json_lines_" + name;
    std::ofstream(p) << text;
    return p;
  };
  auto error_of = [](auto f) -> std::string {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string c = write("c.json",
                              "{\"scene\": {\"triangles\": [[[0,0,0],[1,0,0],[0,1,0]]]},\n"
                              " \"kernel\": {\"h\": 0.5},\n"
                              " \"queries\": [{\"x\": [0, 0, 0]},\n"
                              "             {\"x\": [0, \"zero\", 0]}]}\n");
  const std::string e = error_of([&] { load_case(c); });
  CAPTURE(e);
  CHECK(e.rfind(c + ":4: queries[1].x[1]", 0) == 0);
  const std::string p = write("p.json",
                              "{\"photons\": [\n"
                              "  {\"p\": [0,0,0], \"ancestor\": [0,0,1], \"power\": 1, \"tri\": 0},\n"
                              "  {\"p\": [0,0,0], \"ancestor\": [0,0,1], \"power\": 1, \"tri\": 4}\n"
                              "]}\n");
  const std::string pe = error_of([&] { load_photons(p, 1); });
  CAPTURE(pe);
  CHECK(pe.rfind(p + ":3: photons[1].tri: out of range", 0) == 0);
  const std::string s = write("s.json", "{\"photons\": [\n  {\"p\": [0,0,0],\n   \"power\": 1e999}]}\n");
  const std::string se = error_of([&] { load_photons(s, 1); });
  CAPTURE(se);
  CHECK(se.rfind(s + ":3: malformed JSON", 0) == 0);
}
