#!/usr/bin/env bash
# CLI tests of `vkd factor` (stochastic methods) and `vkd check`, run by ctest:
#   cli_test.sh PATH_TO_VKD SOURCE_DIR
# Expected values come from `vkd factor --method exact` (the reference), never from recorded output.
set -uo pipefail
vkd=$1
src=$2
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
case_file=$src/cases/default/case.json
fails=0
expect() {  # expect NAME WANTED_EXIT COMMAND...
  local name=$1 want=$2
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ "$rc" -eq "$want" ]; then
    echo "ok   $name"
  else
    echo "FAIL $name: exit $rc, wanted $want"
    sed 's/^/     /' "$tmp/out" "$tmp/err" | head -20
    fails=$((fails + 1))
  fi
}
# edit FILE PYTHON_EXPR: applies an expression on the parsed JSON `j` and writes FILE.out
edit() {
  "$py" -c "import json,sys; j=json.load(open(sys.argv[1])); $2; json.dump(j, open(sys.argv[2],'w'))" "$1" "$3"
}

"$vkd" factor "$case_file" --method exact --out "$tmp/exact.json" || { echo "FAIL exact factors"; exit 1; }
expect "check passes on the exact factors" 0 "$vkd" check "$case_file" "$tmp/exact.json"
edit "$tmp/exact.json" "j['queries'][0]['observer'] *= 1 + 1e-6" "$tmp/pert.json"
expect "check fails on an observer factor perturbed by 1e-6 relative" 1 "$vkd" check "$case_file" "$tmp/pert.json"
edit "$tmp/exact.json" "j['queries'][1]['ancestors'][0] *= 1 - 1e-6" "$tmp/pert2.json"
expect "check fails on an ancestor factor perturbed by 1e-6 relative" 1 "$vkd" check "$case_file" "$tmp/pert2.json"
edit "$tmp/exact.json" "[q.pop(k, None) for q in j['queries'] for k in ('observer','ancestors','area','photons','skipped','time_s')]" "$tmp/fullonly.json"
expect "check accepts results that claim only some factors" 0 "$vkd" check "$case_file" "$tmp/fullonly.json"

for m in mc mc-stratified mc-cv; do
  "$vkd" factor "$case_file" --method $m --samples 65536 --seed 3 --out "$tmp/$m.json" || { echo "FAIL factor $m"; fails=$((fails + 1)); continue; }
  expect "check passes on a genuine $m result (65536 samples)" 0 "$vkd" check "$case_file" "$tmp/$m.json" --junit "$tmp/$m.xml"
  grep -q '<testsuites' "$tmp/$m.xml" && echo "ok   junit written for $m" || { echo "FAIL junit for $m"; fails=$((fails + 1)); }
  # biased: the estimate shifted by 6 of its own standard errors
  edit "$tmp/$m.json" "q=j['queries'][0]; q['observer'] += 6 * max(q['stderr']['observer'], 1e-4 * q['observer'])" "$tmp/$m-biased.json"
  expect "check fails on a biased $m result" 1 "$vkd" check "$case_file" "$tmp/$m-biased.json" --junit "$tmp/$m-biased.xml"
  grep -q '<failure' "$tmp/$m-biased.xml" && echo "ok   junit failure for biased $m" || { echo "FAIL junit failure for $m"; fails=$((fails + 1)); }
  "$vkd" factor "$case_file" --method $m --samples 4096 --seed 9 --threads 1 >"$tmp/t1.json"
  "$vkd" factor "$case_file" --method $m --samples 4096 --seed 9 --threads 2 >"$tmp/t2.json"
  if cmp -s "$tmp/t1.json" "$tmp/t2.json"; then echo "ok   $m identical with 1 and 2 threads"; else echo "FAIL $m differs with 1 and 2 threads"; fails=$((fails + 1)); fi
done
"$vkd" factor "$case_file" --method float-split --threads 1 >"$tmp/t1.json"
"$vkd" factor "$case_file" --method float-split --threads 2 >"$tmp/t2.json"
if cmp -s "$tmp/t1.json" "$tmp/t2.json"; then echo "ok   float-split identical with 1 and 2 threads"; else echo "FAIL float-split differs with 1 and 2 threads"; fails=$((fails + 1)); fi
# a stderr too large for the gate
"$vkd" factor "$case_file" --method mc --samples 16 --seed 1 --out "$tmp/mc16.json"
expect "check fails on stderr above --max-rel-stderr" 1 "$vkd" check "$case_file" "$tmp/mc16.json"

# bad input: exit 2, nothing on stdout
printf '{"queries": [\n' >"$tmp/broken.json"
expect "check: malformed results file is bad input" 2 "$vkd" check "$case_file" "$tmp/broken.json"
grep -q "broken.json:2" "$tmp/err" && echo "ok   message names the file and line" || { echo "FAIL message: $(cat "$tmp/err")"; fails=$((fails + 1)); }
expect "check: missing results file is bad input" 2 "$vkd" check "$case_file" "$tmp/none.json"
edit "$tmp/exact.json" "j['queries'].pop()" "$tmp/short.json"
expect "check: wrong number of queries is bad input" 2 "$vkd" check "$case_file" "$tmp/short.json"
expect "check: --alpha out of range is bad input" 2 "$vkd" check "$case_file" "$tmp/exact.json" --alpha 2
expect "factor: unknown method is bad input" 2 "$vkd" factor "$case_file" --method nope

# vkd report: a small run writes its four files
expect "report runs (2 seeds, 16 and 64 samples)" 0 "$vkd" report "$case_file" --out "$tmp/rep" --seeds 2 --samples 16 64
for f in report.csv report.json report.md error_vs_time.png; do
  [ -s "$tmp/rep/$f" ] && echo "ok   report wrote $f" || { echo "FAIL report did not write $f"; fails=$((fails + 1)); }
done
rows=$(($(wc -l <"$tmp/rep/report.csv") - 1))
# default case: 2 queries with 1 + 1 + 3 and 1 + 1 + 1 factors, 3 estimators, 2 sample counts,
# then float-split and exact once each (tests/tools/report_cli_test.py checks those rows)
[ "$rows" -eq $(((5 + 3) * 3 * 2 + (5 + 3) * 2)) ] && echo "ok   report.csv has one row per case, query, factor, estimator and sample count, and per deterministic method" || { echo "FAIL report.csv rows: $rows"; fails=$((fails + 1)); }

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
