// shard.h: a batch of queries split over independent runs (`--shard I/N`), and the parts merged
// back (`vkd merge`) into what the unsharded run writes.
#pragma once
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "vkd/json_out.h"

namespace vkd {

/// Shard `index` of `count` (0 <= index < count): the queries k with k mod count == index (a
/// strided partition: neighbouring queries, e.g. adjacent pixels of similar cost, spread over
/// the shards). count == 0: not sharded (every query).
struct Shard {
  std::size_t index = 0, count = 0;
  bool sharded() const { return count > 0; }
  bool holds(std::size_t query) const { return !sharded() || query % count == index; }
  /// The queries of a case of `queries` queries that this shard holds, in case order.
  std::vector<std::size_t> select(std::size_t queries) const {
    std::vector<std::size_t> mine;
    for (std::size_t k = 0; k < queries; ++k)
      if (holds(k)) mine.push_back(k);
    return mine;
  }
};

/// Parses "I/N" (decimal, 0 <= I < N, N >= 1). Throws InputError with `what` (e.g. the flag)
/// and the text otherwise.
Shard parse_shard(const std::string& text, const std::string& what);

/// The digest of one run's inputs: the case's digest (vkd/case_digest.h), the command and its
/// output-determining options as (name, value) pairs, in the order given (not --threads, --out,
/// --shard). Parts of one run carry the same run digest; `vkd merge` refuses others.
std::string run_digest(const std::string& case_digest, const std::string& command,
                       const std::vector<std::pair<std::string, std::string>>& options);

/// Marks `out` (a command's whole JSON output, restricted to the shard's queries, in case order)
/// as a part: adds "shard": {"index", "count", "queries" (the case's query count), "run"
/// (run_digest)} after its first key and "index" (the query's position in the case) to each of
/// `out["queries"]`, given their case indices `indices`.
void mark_part(ojson& out, const Shard& s, std::size_t case_queries, const std::string& run,
               const std::vector<std::size_t>& indices);

/// Merges parts (their file names, for messages, and their JSON parsed with every number's text
/// kept: parse_json_raw) into the output of the unsharded run: queries in case order, without the
/// shard marks; a "failed_queries" count is recomputed from the queries' "failures". Throws
/// InputError (one line, naming the part) when a part is not a part, comes from another run
/// (digest or settings), repeats a shard or a query, holds a query outside its shard, or when a
/// shard or a query is missing.
ojson merge_parts(const std::vector<std::pair<std::string, ojson>>& parts);

/// Parses JSON text into ordered JSON whose floating-point numbers are raw_number tokens holding
/// their text as written (so dump_json writes them back digit for digit: 30-digit exact values
/// survive). Throws InputError naming `path` and the line of a syntax error.
ojson parse_json_raw(const std::string& text, const std::string& path);

}  // namespace vkd
