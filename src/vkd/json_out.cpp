#include "vkd/json_out.h"

#include <cmath>
#include <cstdio>

namespace vkd {

namespace {
const std::string kMark = "\x01num:";
}

ojson raw_number(const std::string& text) { return ojson(kMark + text); }

ojson number17(double v) {
  if (!std::isfinite(v)) return ojson(nullptr);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return raw_number(buf);
}

ojson exact_number(const SqrtSum& v, int digits) {
  if (digits <= 0) return number17(v.to_double());
  return raw_number(v.to_decimal(digits));
}

std::string dump_json(const ojson& j) {
  std::string s = j.dump(2);
  const std::string mark = "\"\\u0001num:";
  std::string out;
  out.reserve(s.size());
  std::size_t pos = 0;
  while (true) {
    std::size_t p = s.find(mark, pos);
    if (p == std::string::npos) break;
    out.append(s, pos, p - pos);
    std::size_t e = s.find('"', p + mark.size());
    out.append(s, p + mark.size(), e - (p + mark.size()));
    pos = e + 1;
  }
  out.append(s, pos, std::string::npos);
  return out;
}

}  // namespace vkd
