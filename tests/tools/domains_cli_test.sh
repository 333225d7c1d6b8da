#!/usr/bin/env bash
# ctest: `vkd domains` file contract and bad input (one-line message, exit 2, no partial output).
# Usage: domains_cli_test.sh VKD SOURCE_DIR
set -u
vkd=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
case=$src/cases/occlusion/case.json
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }

"$vkd" domains "$case" --out "$tmp/all" >"$tmp/stdout" 2>"$tmp/stderr"; rc=$?
check "all queries: exit 0" "[ $rc -eq 0 ]"
for f in scene.vtp query-0.vtm query-1.vtm query-0/box.vtp query-0/clipped.vtp query-0/observer.vtp \
         query-0/hidden.vtp query-0/ancestor-0.vtp query-0/ancestor-1.vtp query-0/ancestor-2.vtp \
         query-0/points.vtp query-1/ancestor-0.vtp; do
  check "file $f" "[ -s '$tmp/all/$f' ]"
done
check "no temporary files left" "[ -z \"\$(find '$tmp/all' -name '*.tmp.*')\" ]"
check "Float64 points in observer.vtp" "grep -q 'type=\"Float64\" Name=\"Points\"' '$tmp/all/query-0/observer.vtp'"
check "vtm names the ancestor files" "grep -q 'file=\"query-0/ancestor-2.vtp\"' '$tmp/all/query-0.vtm'"

"$vkd" domains "$case" --out "$tmp/one" --query 1 >/dev/null 2>&1; rc=$?
check "--query 1: exit 0, only query 1" "[ $rc -eq 0 ] && [ -f '$tmp/one/query-1.vtm' ] && [ ! -e '$tmp/one/query-0.vtm' ]"

"$vkd" domains "$case" --out "$tmp/bad" --query 2 >"$tmp/stdout" 2>"$tmp/stderr"; rc=$?
check "--query out of range: exit 2, one line, nothing written" \
  "[ $rc -eq 2 ] && [ \$(wc -l < '$tmp/stderr') -eq 1 ] && [ ! -e '$tmp/bad' ] && [ ! -s '$tmp/stdout' ]"

"$vkd" domains "$tmp/missing.json" --out "$tmp/bad2" >"$tmp/stdout" 2>"$tmp/stderr"; rc=$?
check "missing case: exit 2, one line, nothing written" "[ $rc -eq 2 ] && [ \$(wc -l < '$tmp/stderr') -eq 1 ] && [ ! -e '$tmp/bad2' ]"

touch "$tmp/afile"
"$vkd" domains "$case" --out "$tmp/afile" >"$tmp/stdout" 2>"$tmp/stderr"; rc=$?
check "--out is a file: exit 2, one line" "[ $rc -eq 2 ] && [ \$(wc -l < '$tmp/stderr') -eq 1 ]"

"$vkd" domains "$case" >"$tmp/stdout" 2>"$tmp/stderr"; rc=$?
check "--out missing: exit 2" "[ $rc -eq 2 ]"
exit $fail
