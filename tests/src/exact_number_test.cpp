#include "vkd/exact_number.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

using vkd::SqrtSum;

TEST_CASE("SqrtSum reduces radicands and combines like terms exactly", "[exact_number]") {
  SqrtSum a, b;
  a.add(mpq_class(1), mpq_class(8));  // 2 sqrt(2)
  b.add(mpq_class(2), mpq_class(2));
  REQUIRE(a == b);
  SqrtSum c;
  c.add(mpq_class(3, 4), mpq_class(9, 16));  // 3/4 * 3/4
  SqrtSum d;
  d.add(mpq_class(9, 16), mpq_class(1));
  REQUIRE(c == d);
}

TEST_CASE("SqrtSum rounding is correct against independent values", "[exact_number]") {
  SqrtSum s;
  s.add(mpq_class(1), mpq_class(2));
  REQUIRE(s.to_double() == std::sqrt(2.0));  // sqrt is correctly rounded in IEEE arithmetic
  REQUIRE(s.to_decimal(30) == "1.41421356237309504880168872421");
  SqrtSum t;
  t.add(mpq_class(1, 3), mpq_class(1));
  REQUIRE(t.to_decimal(5) == "3.3333e-1");
  REQUIRE(t.to_double() == 1.0 / 3.0);
  SqrtSum z;
  REQUIRE(z.to_decimal(10) == "0");
  REQUIRE(z.to_double() == 0.0);
}

TEST_CASE("SqrtSum termwise comparison", "[exact_number]") {
  SqrtSum a, b;
  a.add(mpq_class(1), mpq_class(3));
  b.add(mpq_class(2), mpq_class(3));
  b.add(mpq_class(1), mpq_class(1));
  REQUIRE(a.termwise_le(b));
  REQUIRE_FALSE(b.termwise_le(a));
}
