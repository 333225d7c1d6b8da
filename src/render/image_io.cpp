#include "render/image_io.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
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
void put32(std::string& s, unsigned v) {
  for (int i = 3; i >= 0; --i) s.push_back(char((v >> (8 * i)) & 0xFF));
}
void chunk(std::string& out, const char* type, const std::string& data) {
  put32(out, unsigned(data.size()));
  std::string td = std::string(type, 4) + data;
  out += td;
  put32(out, unsigned(crc32(0, reinterpret_cast<const Bytef*>(td.data()), uInt(td.size()))));
}
}  // namespace

std::string encode_png(int w, int h, int channels, const std::vector<unsigned char>& pixels) {
  std::string raw;
  const std::size_t row = std::size_t(w) * std::size_t(channels);
  for (int y = 0; y < h; ++y) {
    raw.push_back('\0');  // filter: none
    raw.append(reinterpret_cast<const char*>(pixels.data()) + std::size_t(y) * row, row);
  }
  uLongf len = compressBound(uLong(raw.size()));
  std::string z(len, '\0');
  if (compress2(reinterpret_cast<Bytef*>(&z[0]), &len, reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()), 9) != Z_OK)
    throw std::runtime_error("zlib: compression failed");
  z.resize(len);
  std::string out = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  put32(ihdr, unsigned(w));
  put32(ihdr, unsigned(h));
  ihdr += char(8);
  ihdr += char(channels == 3 ? 2 : 0);
  ihdr += std::string(3, '\0');
  chunk(out, "IHDR", ihdr);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", "");
  return out;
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
