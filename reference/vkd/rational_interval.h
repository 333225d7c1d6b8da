// rational_interval.h: a certified double interval around an exact rational, cheaply (no MPFR):
// the rational itself when it is a double, else its double widened by one ulp each way. Used by
// the reference's interval filters, which only ever skip work that they prove unnecessary.
#pragma once
#include <gmpxx.h>

#include <CGAL/Interval_nt.h>

#include <cmath>

#include "vkd/exact_number.h"  // is_double

namespace vkd {

/// [q, q] when q is a double (numerator of at most 53 bits over a power of two within the double
/// range: every input double and zero), else [d-, d+] around d = q.get_d(), which lies within one
/// ulp of q (mpq_get_d truncates). Valid in any rounding mode.
inline CGAL::Interval_nt<false> rational_interval(const mpq_class& q) {
  const double d = q.get_d();
  if (is_double(q)) return CGAL::Interval_nt<false>(d);
  return CGAL::Interval_nt<false>(std::nextafter(d, -HUGE_VAL), std::nextafter(d, HUGE_VAL));
}

}  // namespace vkd
