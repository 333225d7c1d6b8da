// The PNGs the render writer (write_render_outputs) writes, decoded with libpng, against the
// tonemapping computed here from the PFMs it writes next to them: STAGE.png and reference.png are
// 255 (clamp(v / p95, 0, 1))^(1/2.2) rounded, p95 the 95th percentile of the reference over the hit
// pixels; STAGE-diff.png maps d = clamp((v - ref) / (mean(ref) / 2), -1, 1) to white at 0, red
// above (g = b = 1 - d), blue below (r = g = 1 + d). The PFMs hold floats, the PNGs were made from
// doubles: a byte may be either of those at the two ends of a 1e-6 relative interval around v.
// The render also reports its steps through the progress callback.
#include <catch2/catch.hpp>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "render/image_io.h"
#include "render/renderer.h"
#include "vkd/case.h"

using namespace vkd;
using namespace vkd::render;

namespace {

struct Decoded {
  int width = 0, height = 0, channels = 0;
  std::vector<unsigned char> px;
};

// libpng's simplified reader; the format asked is the file's own (8-bit grey or RGB, no
// conversion), which the test checks first.
Decoded decode_png(const std::string& path, bool rgb) {
  png_image im;
  std::memset(&im, 0, sizeof im);
  im.version = PNG_IMAGE_VERSION;
  REQUIRE(png_image_begin_read_from_file(&im, path.c_str()) != 0);
  CHECK(im.format == (rgb ? PNG_FORMAT_RGB : PNG_FORMAT_GRAY));
  im.format = rgb ? PNG_FORMAT_RGB : PNG_FORMAT_GRAY;
  Decoded d;
  d.width = int(im.width), d.height = int(im.height), d.channels = rgb ? 3 : 1;
  d.px.resize(PNG_IMAGE_SIZE(im));
  REQUIRE(png_image_finish_read(&im, nullptr, d.px.data(), 0, nullptr) != 0);
  return d;
}

// An independent PFM reader: "Pf", W H, negative scale (little-endian), rows bottom to top.
std::vector<double> read_pfm_here(const std::string& path, int w, int h) {
  std::ifstream in(path, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string head = "Pf\n" + std::to_string(w) + " " + std::to_string(h) + "\n-1.0\n";
  REQUIRE(data.compare(0, head.size(), head) == 0);
  REQUIRE(data.size() == head.size() + 4 * std::size_t(w) * std::size_t(h));
  std::vector<double> v(std::size_t(w) * std::size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const unsigned char* b = reinterpret_cast<const unsigned char*>(data.data()) + head.size() +
                               4 * (std::size_t(h - 1 - y) * std::size_t(w) + std::size_t(x));
      const std::uint32_t u = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
                              std::uint32_t(b[3]) << 24;
      float f;
      std::memcpy(&f, &u, 4);
      v[std::size_t(y) * std::size_t(w) + std::size_t(x)] = f;
    }
  return v;
}

int to_byte(double t) { return int(std::floor(255 * t + 0.5)); }
int tone(double v) { return to_byte(std::pow(std::min(std::max(v, 0.0), 1.0), 1 / 2.2)); }

// The byte must lie between the formula at v (1 - 1e-6) and at v (1 + 1e-6) (monotone in v).
bool within(int got, double lo, double hi, int (*f)(double)) {
  const int a = f(lo), b = f(hi);
  return got >= std::min(a, b) && got <= std::max(a, b);
}

}  // namespace

TEST_CASE("render PNGs decode (libpng) to the tonemapping of their PFMs", "[render]") {
  Case c = load_case(std::string(VKD_SOURCE_DIR) + "/cases/half/case.json", false);
  RenderCase rc = load_render_case(c);
  rc.camera.width = 12, rc.camera.height = 9;
  RenderSettings s;
  s.normalize = Normalization::Exact;
  s.photons = 3000;
  s.reference_samples = 8;
  s.stages = {Stage::None, Stage::VONOVANA};
  std::vector<std::pair<long, long>> calls;  // the progress steps: hits and mask, reference, photons, 2 stages
  const RenderResult r = vkd::render::render(c, rc, s, [&](long done, long total) { calls.emplace_back(done, total); });
  CHECK(calls == std::vector<std::pair<long, long>>{{1, 5}, {2, 5}, {3, 5}, {4, 5}, {5, 5}});
  const auto dir = std::filesystem::temp_directory_path() / ("vkd_image_io_test_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  write_render_outputs(dir.string(), r);
  const int w = rc.camera.width, h = rc.camera.height;
  const std::size_t n = std::size_t(w) * std::size_t(h);

  const std::vector<double> ref = read_pfm_here((dir / "reference.pfm").string(), w, h);
  std::vector<double> hit_ref;
  double mean = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (r.hit[i]) hit_ref.push_back(ref[i]), mean += ref[i];
  REQUIRE(hit_ref.size() > n / 2);
  mean /= double(hit_ref.size());
  std::sort(hit_ref.begin(), hit_ref.end());
  const double p95 = hit_ref[std::size_t(0.95 * double(hit_ref.size() - 1))];
  REQUIRE(p95 > 0);
  REQUIRE(mean > 0);
  const double lo = 1 - 1e-6, hi = 1 + 1e-6;

  long checked = 0, mid = 0;
  for (const std::string name : {"reference", "none", "VONOVANA"}) {
    INFO(name);
    const std::vector<double> v = read_pfm_here((dir / (name + ".pfm")).string(), w, h);
    const Decoded png = decode_png((dir / (name + ".png")).string(), false);
    REQUIRE(png.width == w);
    REQUIRE(png.height == h);
    for (std::size_t i = 0; i < n; ++i) {
      INFO("pixel " << i << " value " << v[i]);
      CHECK(within(png.px[i], v[i] / p95 * lo, v[i] / p95 * hi, tone));
      ++checked;
      mid += png.px[i] > 0 && png.px[i] < 255;
    }
    if (name == "reference") continue;
    const Decoded diff = decode_png((dir / (name + "-diff.png")).string(), true);
    REQUIRE(diff.width == w);
    REQUIRE(diff.height == h);
    const double scale = 0.5 * mean;
    for (std::size_t i = 0; i < n; ++i) {
      INFO("difference pixel " << i << ": " << v[i] << " - " << ref[i]);
      // (r, g, b) as functions of d: red stays 255 for d >= 0, blue for d <= 0
      auto red = [](double t) { return to_byte(t > 0 ? 1 : 1 + t); };
      auto blue = [](double t) { return to_byte(t > 0 ? 1 - t : 1); };
      auto green = [](double t) { return to_byte(t > 0 ? 1 - t : 1 + t); };
      // the float rounding of v and ref (1e-6 relative of each) widens d by this much at most
      const double slack = 1e-6 * (std::fabs(v[i]) + std::fabs(ref[i])) / scale;
      const double d0 = std::min(std::max((v[i] - ref[i]) / scale, -1.0), 1.0);
      const double dl = std::max(d0 - slack, -1.0), dh = std::min(d0 + slack, 1.0);
      for (auto [c, f] : {std::pair<int, int (*)(double)>{0, red}, {1, green}, {2, blue}}) {
        const int got = diff.px[3 * i + std::size_t(c)];
        // each channel is monotone on either side of 0: check the ends and 0 when it lies between
        int a = f(dl), b = f(dh), m = dl < 0 && dh > 0 ? f(0) : a;
        CHECK((got >= std::min({a, b, m}) && got <= std::max({a, b, m})));
      }
      ++checked;
    }
  }
  CHECK(checked == long(5 * n));
  CHECK(mid > long(n));  // the images are not all black or all white: the comparison means something
  std::filesystem::remove_all(dir);
}

TEST_CASE("encode_png: grey and RGB bytes decode back unchanged", "[render]") {
  const int w = 7, h = 5;
  std::vector<unsigned char> grey(std::size_t(w * h)), rgb(std::size_t(3 * w * h));
  for (std::size_t i = 0; i < grey.size(); ++i) grey[i] = (unsigned char)(37 * i + 11);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = (unsigned char)(101 * i + 3);
  const auto dir = std::filesystem::temp_directory_path() / ("vkd_image_io_test_encode_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  for (bool is_rgb : {false, true}) {
    const std::string path = (dir / (is_rgb ? "rgb.png" : "grey.png")).string();
    std::ofstream(path, std::ios::binary) << encode_png(w, h, is_rgb ? 3 : 1, is_rgb ? rgb : grey);
    const Decoded d = decode_png(path, is_rgb);
    CHECK(d.width == w);
    CHECK(d.height == h);
    CHECK(d.px == (is_rgb ? rgb : grey));
  }
  CHECK_THROWS(encode_png(w, h, 2, grey));
  CHECK_THROWS(encode_png(w, h, 1, rgb));
  std::filesystem::remove_all(dir);
}
