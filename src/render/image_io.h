// image_io.h: monochrome HDR images and their files: PFM (float, lossless), an 8-bit tonemapped PNG
// and a false-colour signed-difference PNG on a fixed scale. PNG through libpng.
// Every file is written atomically (write_file_atomic).
#pragma once
#include <string>
#include <vector>

namespace vkd::render {

/// Row 0 is the top row; values are radiance (W m^-2 sr^-1).
struct Image {
  int width = 0, height = 0;
  std::vector<double> v;
  Image() = default;
  Image(int w, int h) : width(w), height(h), v(std::size_t(w) * std::size_t(h), 0.0) {}
  double& at(int x, int y) { return v[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  double at(int x, int y) const { return v[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

/// Greyscale PFM ("Pf", little-endian float, rows bottom to top as the format requires).
void write_pfm(const std::string& path, const Image& img);
/// Reads a greyscale PFM written by write_pfm (for tests and comparisons).
Image read_pfm(const std::string& path);
/// Tonemapped PNG: v * exposure, clamped to [0, 1], gamma 1/2.2, greyscale.
void write_png_tonemapped(const std::string& path, const Image& img, double exposure);
/// Difference (img - ref) / scale clamped to [-1, 1] in a blue-white-red map (red: too bright).
void write_png_difference(const std::string& path, const Image& img, const Image& ref, double scale);
/// An 8-bit PNG (libpng) from rows of pixels, top row first (channels 1: grey, 3: RGB).
std::string encode_png(int w, int h, int channels, const std::vector<unsigned char>& pixels);

}  // namespace vkd::render
