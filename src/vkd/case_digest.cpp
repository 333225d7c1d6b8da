// case_digest.cpp: SHA-256 of a canonical serialization of a case (see case_digest.h).
#include "vkd/case_digest.h"

#include <openssl/evp.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace vkd {

namespace {

/// Feeds fixed-width little-endian fields into one SHA-256 computation.
class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new(), EVP_MD_CTX_free) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
      throw std::runtime_error("SHA-256 (OpenSSL) is not available");
  }
  void bytes(const void* p, std::size_t n) {
    if (EVP_DigestUpdate(ctx_.get(), p, n) != 1) throw std::runtime_error("SHA-256 update failed");
  }
  void u64(std::uint64_t v) {
    unsigned char b[8];
    for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
    bytes(b, 8);
  }
  void f64(double d) {  // the bit pattern: -0.0 and 0.0 differ, as they do for the input
    std::uint64_t v;
    std::memcpy(&v, &d, 8);
    u64(v);
  }
  void vec(const Vec3& v) {
    for (double d : v) f64(d);
  }
  void tag(const char* s) {  // a field name, length-prefixed: the stream parses one way only
    const std::size_t n = std::strlen(s);
    u64(n);
    bytes(s, n);
  }
  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    if (EVP_DigestFinal_ex(ctx_.get(), md, &n) != 1) throw std::runtime_error("SHA-256 final failed");
    static const char* digits = "0123456789abcdef";
    std::string s = "sha256:";
    for (unsigned int i = 0; i < n; ++i) {
      s += digits[md[i] >> 4];
      s += digits[md[i] & 15];
    }
    return s;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx_;
};

}  // namespace

std::string sha256_digest(const std::string& bytes) {
  Sha256 h;
  h.bytes(bytes.data(), bytes.size());
  return h.hex();
}

std::string case_digest(const Case& c) {
  Sha256 h;
  h.tag(kExactContractVersion);
  h.tag("triangles");
  h.u64(c.scene.triangles.size());
  for (const Triangle& t : c.scene.triangles)
    for (const Vec3& v : t) h.vec(v);
  h.tag("kernel");
  h.vec(c.kernel.h);
  h.tag("observer");
  h.u64(c.observer ? 1 : 0);
  if (c.observer) h.vec(*c.observer);
  h.tag("queries");
  h.u64(c.queries.size());
  for (const Query& q : c.queries) {
    h.vec(q.x);
    h.u64(q.ancestors.size());
    for (const Vec3& a : q.ancestors) h.vec(a);
    h.u64(q.photons.size());
    for (const PhotonProbe& p : q.photons) {
      h.vec(p.p);
      h.vec(p.ancestor);
    }
  }
  return h.hex();
}

}  // namespace vkd
