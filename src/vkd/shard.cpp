#include "vkd/shard.h"

#include <algorithm>
#include <charconv>
#include <map>
#include <set>
#include <stdexcept>

#include "vkd/case_digest.h"  // sha256_digest
#include "vkd/error.h"
#include "vkd/json_lines.h"

namespace vkd {

Shard parse_shard(const std::string& text, const std::string& what) {
  auto bad = [&] { return InputError(what + " " + text + ": expected I/N with 0 <= I < N (e.g. 0/4 .. 3/4)"); };
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw bad();
  auto num = [&](std::size_t b, std::size_t e) {
    std::size_t v = 0;
    if (b == e) throw bad();
    auto r = std::from_chars(text.data() + b, text.data() + e, v);
    if (r.ec != std::errc() || r.ptr != text.data() + e) throw bad();
    return v;
  };
  Shard s;
  s.index = num(0, slash);
  s.count = num(slash + 1, text.size());
  if (s.count < 1 || s.index >= s.count) throw bad();
  return s;
}

std::string run_digest(const std::string& case_digest, const std::string& command,
                       const std::vector<std::pair<std::string, std::string>>& options) {
  // Length-prefixed fields: the byte stream parses one way only.
  std::string b;
  auto field = [&](const std::string& f) { b += std::to_string(f.size()) + ":" + f; };
  field(case_digest);
  field(command);
  for (const auto& [k, v] : options) {
    field(k);
    field(v);
  }
  return sha256_digest(b);
}

void mark_part(ojson& out, const Shard& s, std::size_t case_queries, const std::string& run,
               const std::vector<std::size_t>& indices) {
  ojson marked = ojson::object();
  bool first = true;
  for (auto it = out.begin(); it != out.end(); ++it) {
    marked[it.key()] = std::move(it.value());
    if (first) {
      marked["shard"] = {{"index", s.index}, {"count", s.count}, {"queries", case_queries}, {"run", run}};
      first = false;
    }
  }
  ojson& q = marked["queries"];
  for (std::size_t i = 0; i < q.size(); ++i) {
    ojson e = ojson::object();
    e["index"] = indices.at(i);
    for (auto it = q[i].begin(); it != q[i].end(); ++it) e[it.key()] = std::move(it.value());
    q[i] = std::move(e);
  }
  out = std::move(marked);
}

namespace {

std::size_t count_field(const ojson& o, const char* key, const std::string& file) {
  if (!o.contains(key) || !o[key].is_number_unsigned()) throw input_error(file, 0, std::string("shard.") + key + ": expected a count");
  return o[key].get<std::size_t>();
}

// The part minus what differs between the parts of one run.
ojson settings(const ojson& part) {
  ojson s = part;
  s.erase("shard");
  s.erase("queries");
  s.erase("failed_queries");
  return s;
}

}  // namespace

ojson merge_parts(const std::vector<std::pair<std::string, ojson>>& parts) {
  if (parts.empty()) throw InputError("vkd merge: no parts given");
  struct Info {
    std::size_t index, count, queries;
    std::string run;
  };
  std::vector<Info> info;
  for (const auto& [file, j] : parts) {
    if (!j.is_object() || !j.contains("shard") || !j["shard"].is_object())
      throw input_error(file, 0, "not a shard part (no \"shard\": made without --shard?)");
    const ojson& s = j["shard"];
    Info i{count_field(s, "index", file), count_field(s, "count", file), count_field(s, "queries", file), ""};
    if (!s.contains("run") || !s["run"].is_string()) throw input_error(file, 0, "shard.run: expected the run's digest");
    i.run = s["run"].get<std::string>();
    if (i.count < 1 || i.index >= i.count) throw input_error(file, 0, "shard: index must be in 0..count-1");
    if (!j.contains("queries") || !j["queries"].is_array()) throw input_error(file, 0, "expected \"queries\": [...]");
    info.push_back(i);
  }
  const std::string& first = parts[0].first;
  const ojson base = settings(parts[0].second);
  std::map<std::size_t, std::size_t> shard_part;  // shard index -> part
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const std::string& file = parts[p].first;
    if (info[p].run != info[0].run || info[p].count != info[0].count || info[p].queries != info[0].queries ||
        settings(parts[p].second) != base)
      throw input_error(file, 0, "a part of another run than " + first + " (another case, options or shard count)");
    auto [it, fresh] = shard_part.emplace(info[p].index, p);
    if (!fresh)
      throw input_error(file, 0, "shard " + std::to_string(info[p].index) + "/" + std::to_string(info[p].count) +
                                     " given twice (also " + parts[it->second].first + ")");
  }
  const std::size_t count = info[0].count, total = info[0].queries;
  for (std::size_t s = 0; s < count; ++s)
    if (!shard_part.count(s))
      throw InputError("vkd merge: shard " + std::to_string(s) + "/" + std::to_string(count) + " of the run of " + first +
                       " is missing (" + std::to_string(parts.size()) + " of " + std::to_string(count) + " parts given)");
  std::vector<const ojson*> by_index(total, nullptr);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const std::string& file = parts[p].first;
    for (const ojson& q : parts[p].second["queries"]) {
      if (!q.is_object() || !q.contains("index") || !q["index"].is_number_unsigned())
        throw input_error(file, 0, "a query without its \"index\"");
      const std::size_t k = q["index"].get<std::size_t>();
      if (k >= total || k % count != info[p].index)
        throw input_error(file, 0, "query " + std::to_string(k) + " does not belong to shard " +
                                       std::to_string(info[p].index) + "/" + std::to_string(count));
      if (by_index[k]) throw input_error(file, 0, "query " + std::to_string(k) + " appears twice");
      by_index[k] = &q;
    }
  }
  for (std::size_t k = 0; k < total; ++k)
    if (!by_index[k])
      throw input_error(parts[shard_part[k % count]].first, 0, "query " + std::to_string(k) + " of its shard is missing");
  ojson out = ojson::object();
  for (auto it = parts[0].second.begin(); it != parts[0].second.end(); ++it) {
    if (it.key() == "shard") continue;
    if (it.key() == "queries") {
      ojson qs = ojson::array();
      for (const ojson* q : by_index) {
        ojson e = *q;
        e.erase("index");
        qs.push_back(std::move(e));
      }
      out["queries"] = std::move(qs);
    } else if (it.key() == "failed_queries") {
      std::size_t failed = 0;
      for (const ojson* q : by_index) failed += q->contains("failures") && !(*q)["failures"].empty();
      out["failed_queries"] = failed;
    } else {
      out[it.key()] = it.value();
    }
  }
  return out;
}

namespace {

/// nlohmann SAX handler building ordered JSON with floating-point numbers as raw_number tokens.
class RawSax {
 public:
  using number_integer_t = ojson::number_integer_t;
  using number_unsigned_t = ojson::number_unsigned_t;
  using number_float_t = ojson::number_float_t;
  using string_t = ojson::string_t;
  using binary_t = ojson::binary_t;

  bool null() { return put(ojson(nullptr)); }
  bool boolean(bool v) { return put(ojson(v)); }
  // The lexer reports non-negative integers as unsigned: a signed zero here was written "-0".
  bool number_integer(number_integer_t v) { return put(v == 0 ? raw_number("-0") : ojson(v)); }
  bool number_unsigned(number_unsigned_t v) { return put(ojson(v)); }
  bool number_float(number_float_t, const string_t& s) { return put(raw_number(s)); }
  bool string(string_t& v) { return put(ojson(v)); }
  bool binary(binary_t&) { return false; }
  bool start_object(std::size_t) { return open(ojson::object()); }
  bool key(string_t& k) {
    key_ = k;
    return true;
  }
  bool end_object() { return close(); }
  bool start_array(std::size_t) { return open(ojson::array()); }
  bool end_array() { return close(); }
  // A syntax error leaves the parser as the exception nlohmann would have thrown (its byte offset
  // names the line: json_syntax_error).
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    if (const auto* pe = dynamic_cast<const ojson::parse_error*>(&e)) throw *pe;
    throw std::runtime_error(e.what());
  }

  ojson root;

 private:
  // Where the next value goes: the root, the end of the array on top, or the key just read.
  ojson& place(ojson v) {
    if (stack_.empty()) return root = std::move(v);
    if (stack_.back()->is_array()) {
      stack_.back()->push_back(std::move(v));
      return stack_.back()->back();
    }
    return (*stack_.back())[key_] = std::move(v);
  }
  bool put(ojson v) {
    place(std::move(v));
    return true;
  }
  bool open(ojson v) {
    stack_.push_back(&place(std::move(v)));
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }
  std::vector<ojson*> stack_;  // pointers stay valid: a container is only appended to while it is the top
  std::string key_;
};

}  // namespace

ojson parse_json_raw(const std::string& text, const std::string& path) {
  RawSax sax;
  try {
    ojson::sax_parse(text, &sax);
  } catch (const std::exception& e) {
    throw json_syntax_error(path, text, e);
  }
  return std::move(sax.root);
}

}  // namespace vkd
