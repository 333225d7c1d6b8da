#include "render/image_io.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>

#include "vkd/atomic_file.h"

namespace vkd::render {

void write_pfm(const std::string& path, const Image& img) {
  std::string s = "Pf\n" + std::to_string(img.width) + " " + std::to_string(img.height) + "\n-1.0\n";
  for (int y = img.height - 1; y >= 0; --y)
    for (int x = 0; x < img.width; ++x) {
      float f = float(img.at(x, y));
      char b[4];
      std::memcpy(b, &f, 4);  // x86-64: little-endian, as the -1.0 scale says
      s.append(b, 4);
    }
  write_file_atomic(path, s);
}

Image read_pfm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int w = 0, h = 0;
  double scale = 0;
  if (!(in >> magic >> w >> h >> scale) || magic != "Pf" || scale >= 0) throw std::runtime_error(path + ": not a greyscale little-endian PFM");
  in.get();
  Image img(w, h);
  for (int y = h - 1; y >= 0; --y)
    for (int x = 0; x < w; ++x) {
      float f;
      if (!in.read(reinterpret_cast<char*>(&f), 4)) throw std::runtime_error(path + ": truncated PFM");
      img.at(x, y) = f;
    }
  return img;
}

namespace {

// libpng reports errors through longjmp; the state the jump crosses is plain C (no destructor runs
// between setjmp and the jump), and the message is kept for the exception thrown after it.
struct PngSink {
  std::string data;
  char error[200] = "";
};

void png_append(png_structp png, png_bytep bytes, png_size_t n) {
  bool ok = true;
  try {  // no exception crosses libpng's C frames
    static_cast<PngSink*>(png_get_io_ptr(png))->data.append(reinterpret_cast<const char*>(bytes), n);
  } catch (const std::bad_alloc&) {
    ok = false;
  }
  if (!ok) png_error(png, "out of memory");
}
void png_flush(png_structp) {}
[[noreturn]] void png_fail(png_structp png, png_const_charp msg) {
  std::snprintf(static_cast<PngSink*>(png_get_error_ptr(png))->error, sizeof(PngSink::error), "%s", msg);
  png_longjmp(png, 1);
}

// Returns false on a libpng error (message in sink.error). Rows as given, filter none, zlib level 9
// and the whole image in one IDAT: the bytes the zlib encoder this replaced wrote.
bool png_write(PngSink& sink, int w, int h, int channels, const unsigned char* pixels) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, png_fail, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  png_set_write_fn(png, &sink, png_append, png_flush);
  png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), 8, channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_compression_level(png, 9);
  const std::size_t row = std::size_t(w) * std::size_t(channels);
  const std::size_t raw = (row + 1) * std::size_t(h);
  png_set_compression_buffer_size(png, raw + raw / 1000 + 64 < PNG_UINT_31_MAX ? png_size_t(raw + raw / 1000 + 64)
                                                                                : png_size_t(PNG_UINT_31_MAX));
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) png_write_row(png, pixels + std::size_t(y) * row);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::string encode_png(int w, int h, int channels, const std::vector<unsigned char>& pixels) {
  if (w < 1 || h < 1 || (channels != 1 && channels != 3) ||
      pixels.size() != std::size_t(w) * std::size_t(h) * std::size_t(channels))
    throw std::invalid_argument("encode_png: " + std::to_string(w) + "x" + std::to_string(h) + "x" +
                                std::to_string(channels) + " image with " + std::to_string(pixels.size()) + " bytes");
  PngSink sink;
  if (!png_write(sink, w, h, channels, pixels.data())) throw std::runtime_error(std::string("libpng: ") + sink.error);
  return std::move(sink.data);
}

void write_png_tonemapped(const std::string& path, const Image& img, double exposure) {
  std::vector<unsigned char> px(img.v.size());
  for (std::size_t i = 0; i < px.size(); ++i) {
    double t = std::clamp(img.v[i] * exposure, 0.0, 1.0);
    px[i] = (unsigned char)std::lround(255 * std::pow(t, 1 / 2.2));
  }
  write_file_atomic(path, encode_png(img.width, img.height, 1, px));
}

void write_png_difference(const std::string& path, const Image& img, const Image& ref, double scale) {
  std::vector<unsigned char> px(3 * img.v.size());
  for (std::size_t i = 0; i < img.v.size(); ++i) {
    double d = scale > 0 ? std::clamp((img.v[i] - ref.v[i]) / scale, -1.0, 1.0) : 0.0;
    double r = 1, g = 1, b = 1;  // white at zero; red positive, blue negative
    if (d > 0) g = b = 1 - d;
    else r = g = 1 + d;
    px[3 * i] = (unsigned char)std::lround(255 * r);
    px[3 * i + 1] = (unsigned char)std::lround(255 * g);
    px[3 * i + 2] = (unsigned char)std::lround(255 * b);
  }
  write_file_atomic(path, encode_png(img.width, img.height, 3, px));
}

}  // namespace vkd::render
