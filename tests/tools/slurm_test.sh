#!/usr/bin/env bash
# Sharding over a real Slurm, run by ctest:
#   slurm_test.sh PATH_TO_VKD SOURCE_DIR
# Starts a private single-node Slurm (tools/slurm/local-cluster) in a temporary folder, runs
# tools/slurm/submit --shards 4 --wait on repository cases (factor and estimate), and compares each
# merged file with the unsharded run, byte for byte once the time_s values are blanked.
# Exit 77 (skipped) with the reason when Slurm cannot start here (packages missing, daemons not
# coming up), unless VKD_REQUIRE_SLURM=1 (CI), where that is a failure. Every daemon started is
# stopped, by the pid started, on every exit path.
set -uo pipefail
[ $# -eq 2 ] || { echo "usage: $0 PATH_TO_VKD SOURCE_DIR" >&2; exit 2; }
vkd=$(readlink -f "$1")
src=$(readlink -f "$2")
py=/usr/bin/python3
lc=$src/tools/slurm/local-cluster
tmp=$(mktemp -d)
chmod 711 "$tmp"   # munged wants the folders above its socket searchable by all
cluster=$tmp/cluster
cleanup() {
  "$lc" stop "$cluster" >"$tmp/stop.log" 2>&1 || { echo "FAIL local-cluster stop:"; cat "$tmp/stop.log"; }
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM   # through the EXIT trap
skip() {
  if [ "${VKD_REQUIRE_SLURM:-0}" = 1 ]; then
    echo "FAIL (VKD_REQUIRE_SLURM=1): $*" >&2
    exit 1
  fi
  echo "skipped: $*" >&2
  exit 77
}

for p in munged slurmctld slurmd sbatch; do
  command -v $p >/dev/null || [ -x /usr/sbin/$p ] || skip "$p not installed (tools/setup installs slurm-wlm and munge)"
done
# ctest's timeout kills the test with SIGKILL, which no trap sees: a watchdog outside the test's
# process tree stops the cluster once the test is gone (a no-op after a normal cleanup)
( setsid sh -c 'while kill -0 "$0" 2>/dev/null; do sleep 1; done
                [ -f "$1/pids" ] && "$2" stop "$1"; rm -rf "$3"' $$ "$cluster" "$lc" "$tmp" </dev/null >/dev/null 2>&1 & )
t0=$SECONDS
if ! "$lc" start "$cluster" >"$tmp/start.log" 2>&1; then
  sed 's/^/     /' "$tmp/start.log" | tail -n 40 >&2
  skip "the local Slurm did not start ($(grep 'local-cluster: ' "$tmp/start.log" | grep -Ev ': (started|wrote|start failed|stopped)' | tail -n 1 | tail -c 300))"
fi
echo "ok   local Slurm started in $((SECONDS - t0))s"
export SLURM_CONF=$cluster/slurm.conf
unset $(compgen -e | grep '^SBATCH_') 2>/dev/null   # no partition, account, ... meant for another cluster

fails=0
fail() { echo "FAIL $*"; fails=$((fails + 1)); }
# blank FILE: the JSON text with every "time_s" value replaced by 0 (the only bytes that may differ)
blank() { sed -E 's/("time_s"[[:space:]]*:[[:space:]]*)[-+0-9.eE]+/\10/g' "$1"; }
# sharded NAME SHARDS SUBCOMMAND CASE [VKD OPTIONS...]: unsharded run, submit --wait, comparison
sharded() {
  local name=$1 n=$2 sub=$3 case_file=$4
  shift 4
  local d=$tmp/$name
  mkdir -p "$d"
  if ! "$vkd" "$sub" "$case_file" "$@" --out "$d/unsharded.json" 2>"$d/err"; then
    fail "$name: unsharded $sub: $(head -c 300 "$d/err")"
    return
  fi
  local t=$SECONDS
  if ! (cd "$d" && timeout 240 "$src/tools/slurm/submit" --shards "$n" --cpus-per-task 1 --vkd "$vkd" --wait --out merged.json \
        -- "$sub" "$case_file" "$@") >"$d/submit.log" 2>&1; then
    fail "$name: submit --shards $n --wait:"
    sed 's/^/     /' "$d/submit.log"
    for f in "$d"/merged.json.parts/logs/*.out; do
      [ -s "$f" ] && { echo "     --- $f"; sed 's/^/     /' "$f" | tail -n 10; }
    done
    return
  fi
  if cmp -s <(blank "$d/unsharded.json") <(blank "$d/merged.json"); then
    echo "ok   $name: $n shards merged equal the unsharded run (time_s aside), $((SECONDS - t))s"
  else
    fail "$name: merged differs from unsharded (time_s blanked):"
    diff <(blank "$d/unsharded.json") <(blank "$d/merged.json") | head -n 20 | sed 's/^/     /'
  fi
}

# cases/default with five more floor queries (7 in all: shards of 2, 2, 2 and 1 queries)
case7=$tmp/case7.json
"$py" - "$src/cases/default/case.json" "$case7" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
j['note'] = 'slurm_test.sh: ' + j['note'] + '; five more queries on the floor'
j['queries'] += [{'x': [-1.0, 0, -1.0]}, {'x': [-0.2, 0, 0.0]}, {'x': [0.3, 0, 0.5]},
                 {'x': [-1.2, 0, 1.0], 'ancestors': [[-1.5, 1.2, 0.3]]}, {'x': [1.0, 0, -1.0], 'ancestors': [[1.0, 0.8, 0.0]]}]
json.dump(j, open(sys.argv[2], 'w'), indent=1)
EOF
photons=$tmp/photons.csv
cat >"$photons" <<'EOF'
px,py,pz,ax,ay,az,power,tri
0.05,0,0.02,1.0,0.8,0.0,1,0
-0.45,0,0.25,-1,1,0,1,1
-0.55,0,0.1,-1.5,1.2,0.3,2,1
0.07,0,-0.1,0.5,2,0,1,0
-1.05,0,-0.9,-1.5,1.2,0.3,1,1
0.35,0,0.45,0.5,2,0,1,0
EOF

sharded factor7 4 factor "$case7" --method exact
sharded estimate7 4 estimate "$case7" --photons "$photons"
# more shards than queries: shards 2 and 3 of cases/occlusion (2 queries) are empty
sharded factor_empty_shards 4 factor "$src/cases/occlusion/case.json" --method exact

# a failing shard: --wait reports it (exit 1) and the merge job never runs
d=$tmp/badshard
mkdir -p "$d"
(cd "$d" && "$src/tools/slurm/submit" --shards 2 --cpus-per-task 1 --vkd "$vkd" --wait --out merged.json \
   -- factor "$d/missing-case.json" --method exact) >"$d/log" 2>&1
rc=$?
# (submit refuses a missing case before submitting: exit 2, nothing queued)
if [ $rc -eq 2 ] && [ -z "$(squeue -h -o %i)" ]; then echo "ok   submit refuses a missing case (exit 2, nothing queued)"
else fail "submit on a missing case: exit $rc, queue: $(squeue -h -o %i | tr '\n' ' ')"; sed 's/^/     /' "$d/log"; fi
echo '{"not": "a case"}' >"$d/bad.json"
(cd "$d" && timeout 240 "$src/tools/slurm/submit" --shards 2 --cpus-per-task 1 --vkd "$vkd" --wait --out merged.json \
   -- factor "$d/bad.json" --method exact) >"$d/log" 2>&1
rc=$?
if [ $rc -eq 1 ] && grep -q 'shard' "$d/log" && [ ! -e "$d/merged.json" ]; then echo "ok   a failing shard: --wait exits 1 naming the shards, no merged file"
else fail "a failing shard: exit $rc, merged file $( [ -e "$d/merged.json" ] && echo written || echo absent)"; sed 's/^/     /' "$d/log"; fi

if [ $fails -ne 0 ]; then
  echo "$fails failure(s)"
  exit 1
fi
echo "all passed"
