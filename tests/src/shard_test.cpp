#include "vkd/shard.h"

#include <catch2/catch.hpp>

#include "vkd/error.h"

using namespace vkd;

TEST_CASE("parse_shard: I/N with 0 <= I < N") {
  const Shard s = parse_shard("2/7", "--shard");
  CHECK(s.index == 2);
  CHECK(s.count == 7);
  CHECK(s.holds(2));
  CHECK(s.holds(9));
  CHECK_FALSE(s.holds(3));
  CHECK(Shard{}.holds(3));  // not sharded: every query
  for (const char* bad : {"7/7", "1/0", "0/", "/3", "a/3", "1/3x", "-1/3", "13", "", "1//3"}) {
    CAPTURE(bad);
    CHECK_THROWS_AS(parse_shard(bad, "--shard"), InputError);
  }
}

TEST_CASE("parse_json_raw: numbers come back as written") {
  ojson j;
  j["a"] = raw_number("0.123456789012345678901234567890");  // 30 digits: a double has 17
  j["neg_zero"] = raw_number("-0");
  j["exp"] = raw_number("1.0000000000000001e-300");
  j["int"] = 512;
  j["neg"] = -3;
  j["list"] = {raw_number("1e+20"), nullptr, true, "x\"\\u00e9\n"};
  j["nested"] = {{"b", {{"c", raw_number("2.5")}}}, {"d", ojson::array()}, {"e", ojson::object()}};
  const std::string text = dump_json(j);
  CAPTURE(text);
  CHECK(dump_json(parse_json_raw(text, "t.json")) == text);
  try {
    parse_json_raw("{\n\"a\": 1,\n,}", "t.json");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("t.json:3:") == 0);
  }
}

TEST_CASE("merge_parts: the parts of one run back in case order") {
  auto part = [](std::size_t i, std::size_t n, std::size_t total, const std::string& run) {
    ojson j;
    j["method"] = "m";
    j["queries"] = ojson::array();
    std::vector<std::size_t> idx;
    for (std::size_t k = i; k < total; k += n) {
      j["queries"].push_back({{"v", raw_number(std::to_string(k) + ".5")}, {"failures", k == 3 ? ojson::array({"x"}) : ojson::array()}});
      idx.push_back(k);
    }
    j["failed_queries"] = 0;
    mark_part(j, Shard{i, n}, total, run, idx);
    return j;
  };
  const std::string run = run_digest("sha256:c", "factor", {{"method", "m"}});
  const ojson merged = merge_parts({{"p1", part(1, 3, 8, run)}, {"p0", part(0, 3, 8, run)}, {"p2", part(2, 3, 8, run)}});
  REQUIRE(merged["queries"].size() == 8);
  for (std::size_t k = 0; k < 8; ++k) {
    CAPTURE(k);
    CHECK(dump_json(merged["queries"][k]["v"]) == std::to_string(k) + ".5");
    CHECK_FALSE(merged["queries"][k].contains("index"));
  }
  CHECK_FALSE(merged.contains("shard"));
  CHECK(merged["failed_queries"] == 1);  // recomputed over all the parts
  CHECK(merged.begin().key() == "method");
  CHECK_THROWS_AS(merge_parts({{"p0", part(0, 3, 8, run)}, {"p2", part(2, 3, 8, run)}}), InputError);
  CHECK_THROWS_AS(merge_parts({{"p0", part(0, 2, 8, run)}, {"p1", part(1, 2, 8, run_digest("sha256:c", "factor", {}))}}),
                  InputError);
  CHECK_THROWS_AS(merge_parts({{"p0", part(0, 2, 8, run)}, {"p1", part(1, 2, 9, run)}}), InputError);
  CHECK(run_digest("sha256:c", "factor", {{"ab", "c"}}) != run_digest("sha256:c", "factor", {{"a", "bc"}}));
}
