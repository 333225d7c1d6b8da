// vkd merge PART.json... --out FILE: the parts of a sharded run (--shard I/N of vkd factor or vkd
// estimate) back into the output of the unsharded run, byte for byte except time_s.
#include <memory>

#include "command.h"
#include "vkd/error.h"
#include "vkd/shard.h"

namespace vkd::cli {

namespace {

struct MergeOptions {
  std::vector<std::string> parts;
  std::string out;
};

int run_merge(const MergeOptions& o) {
  std::vector<std::pair<std::string, ojson>> parts;
  for (const auto& p : o.parts) parts.emplace_back(p, parse_json_raw(read_file_bytes(p, "part"), p));
  emit_json(merge_parts(parts), o.out);  // written only once every part is checked
  return 0;
}

}  // namespace

Command add_merge(CLI::App& app) {
  auto o = std::make_shared<MergeOptions>();
  auto* sub = app.add_subcommand("merge", "merge the parts of a sharded run (--shard I/N) into the unsharded output");
  sub->add_option("parts", o->parts, "every part of one run (JSON, any order)")->required();
  sub->add_option("--out", o->out, "write the merged JSON to this file (atomically) instead of stdout");
  return {sub, [o] { return run_merge(*o); }};
}

}  // namespace vkd::cli
