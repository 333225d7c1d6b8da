#!/usr/bin/env bash
# One shard of a vkd batch per Slurm array task. tools/slurm/submit submits it (and the merge job);
# by hand:
#
#   sbatch --array=0-$((N-1)) --cpus-per-task=C tools/slurm/vkd-array.sbatch \
#          N VKD PARTS SUBCOMMAND CASE [VKD OPTIONS...]
#
# Task I (SLURM_ARRAY_TASK_ID, 0..N-1) runs
#   VKD SUBCOMMAND CASE --shard I/N --threads C --out PARTS/part-I.json VKD OPTIONS...
# with C = SLURM_CPUS_PER_TASK (1 without --cpus-per-task). Shard I holds the case's queries k with
# k mod N = I; `vkd merge PARTS/part-*.json --out FILE` then writes what the unsharded run writes.
#
# Settings are positional arguments, passed to the task verbatim (no --export: its commas would
# split options such as --stages VO,VONO). N is an argument rather than SLURM_ARRAY_TASK_COUNT so
# that failed shards can be run again alone, keeping their shard count:
#   sbatch --array=5,17 --cpus-per-task=C tools/slurm/vkd-array.sbatch N VKD PARTS ...
# VKD, PARTS and CASE must be paths valid on the compute nodes (absolute, on a shared file system);
# relative paths in VKD OPTIONS are resolved in the job's working folder (sbatch's --chdir,
# by default the folder sbatch was run in).
#SBATCH --job-name=vkd-shard
set -euo pipefail
me=vkd-array.sbatch
if [ $# -lt 5 ]; then
  echo "$me: usage: sbatch --array=0-\$((N-1)) $me N VKD PARTS SUBCOMMAND CASE [VKD OPTIONS...]" >&2
  exit 2
fi
shards=$1 vkd=$2 parts=$3 sub=$4 case_file=$5
shift 5
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "$me: not an array task (submit with sbatch --array=0-$((shards - 1)))" >&2
  exit 2
fi
i=$SLURM_ARRAY_TASK_ID
case $shards in '' | *[!0-9]* | 0) echo "$me: N must be a positive integer, not '$shards'" >&2; exit 2 ;; esac
if [ "$i" -ge "$shards" ]; then
  echo "$me: array task $i is not a shard of $shards (use --array=0-$((shards - 1)))" >&2
  exit 2
fi
threads=${SLURM_CPUS_PER_TASK:-1}
mkdir -p -- "$parts"
echo "$me: shard $i/$shards of $case_file on $(hostname), $threads threads, job ${SLURM_ARRAY_JOB_ID:-?}_$i" >&2
exec "$vkd" "$sub" "$case_file" --shard "$i/$shards" --threads "$threads" --out "$parts/part-$i.json" "$@"
