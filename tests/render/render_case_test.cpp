// Case additions of `vkd render`: lights, materials (default, OBJ groups, triangle ranges), camera,
// defaults, errors naming the key, and dropping duplicated triangles.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "render/render_case.h"
#include "vkd/error.h"

using namespace vkd;
using namespace vkd::render;

namespace {

std::string write_tmp(const std::string& name, const std::string& text) {
  auto p = std::filesystem::temp_directory_path() / ("vkd_render_case_" + name);
  std::ofstream(p) << text;
  return p.string();
}

const char* kScene =
    R"("scene": {"triangles": [[[0,0,0],[1,0,0],[1,1,0]], [[0,0,0],[1,1,0],[0,1,0]], [[0,0,0],[1,1,0],[1,0,0]],
                               [[0,0,1],[1,0,1],[1,1,1]]]}, "kernel": {"h": 0.1}, "queries": [{"x": [0.5, 0.2, 0]}])";

}  // namespace

TEST_CASE("render case: lights, materials, camera and defaults", "[render]") {
  Case c = load_case(write_tmp("full.json", std::string("{") + kScene + R"(,
    "observer": [0.5, -2, 0.5],
    "lights": [{"type": "point", "position": [0.5, 0.5, 0.9], "power": 20}, {"type": "area", "triangles": [3], "radiance": 2}],
    "materials": {"default": 0.3, "triangles": {"1-2": 0.9, "3": 0}},
    "camera": {"look_at": [0.5, 0.5, 0], "fov": 45, "resolution": [8, 6]}})"));
  RenderCase rc = load_render_case(c);
  REQUIRE(rc.points.size() == 1);
  CHECK(rc.points[0].power == 20);
  REQUIRE(rc.areas.size() == 1);
  CHECK(rc.areas[0].triangle == 3);
  CHECK(rc.albedo == std::vector<double>{0.3, 0.9, 0.9, 0});
  CHECK(rc.camera.position == Vec3{0.5, -2, 0.5});  // the observer
  CHECK(rc.camera.width == 8);
  CHECK(rc.camera.fov_deg == 45);

  // bare: one point light above the centre, albedo 0.5, 32 x 24
  Case b = load_case(write_tmp("bare.json", std::string("{") + kScene + "}"));
  RenderCase rb = load_render_case(b);
  REQUIRE(rb.points.size() == 1);
  CHECK(rb.points[0].position == Vec3{0.5, 0.5, 0.9});
  CHECK(rb.albedo == std::vector<double>(4, 0.5));
  CHECK(rb.camera.width == 32);
  CHECK(rb.camera.height == 24);

  // errors name the key
  for (const char* bad : {R"("materials": {"default": 1.5})", R"("lights": [{"type": "spot", "position": [0,0,1]}])",
                          R"("camera": {"position": [0,0,5]}, "observer": [0,0,4])", R"("camera": {"fov": 190})",
                          R"("materials": {"triangles": {"7": 0.5}})"}) {
    Case e = load_case(write_tmp("bad.json", std::string("{") + kScene + "," + bad + "}"));
    CHECK_THROWS_AS(load_render_case(e), InputError);
  }
}

TEST_CASE("render case: duplicated triangles are dropped, albedos and lights renumbered", "[render]") {
  Case c = load_case(write_tmp("dup.json", std::string("{") + kScene + R"(,
    "lights": [{"type": "area", "triangles": [2, 3], "radiance": 1}],
    "materials": {"triangles": {"0": 0.1, "1": 0.2, "2": 0.3, "3": 0.4}}})"));
  RenderCase rc = load_render_case(c);
  // triangle 2 has the vertex set of triangle 0
  CHECK(drop_duplicated_triangles(c, rc) == 1);
  REQUIRE(c.scene.triangles.size() == 3);
  CHECK(rc.albedo == std::vector<double>{0.1, 0.2, 0.4});
  REQUIRE(rc.areas.size() == 2);
  CHECK(rc.areas[0].triangle == 0);  // the light on the dropped copy moved to the kept one
  CHECK(rc.areas[1].triangle == 2);
}
