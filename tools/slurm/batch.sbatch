#!/usr/bin/env bash
#SBATCH --job-name=safeplan-batch
#SBATCH --ntasks=1
# One shard of a safeplan batch per array task (tools/slurm/submit writes this line for you):
#   sbatch --array=1-N [--cpus-per-task C] tools/slurm/batch.sbatch BATCH.yaml DIR [N [OPTION...]]
# Task I runs `safeplan batch BATCH.yaml --out DIR/shards/I --shard I/N --workers W OPTION...`
# and then writes safeplan's exit status to DIR/shards/I.exit, which the merge job
# (tools/slurm/merge.sbatch) checks: Slurm's own record of it needs accounting, which a
# cluster may not have. N defaults to the array's size when the array is 1-N; pass it when
# resubmitting some tasks only (e.g. --array=3,7 of 10).
# W: the task's CPUs (--cpus-per-task, else the CPUs Slurm gave the task on its node)
# divided by the batch file's `threads:` (1 when it has none), at least 1; SAFEPLAN_WORKERS
# overrides it. safeplan is $SAFEPLAN (an absolute path; submit sets it), else the one on PATH.
# Paths are used as given: the batch file, DIR and the binary must be on a file system the
# nodes share. A task that is stopped (time limit, scancel, node failure) leaves no .exit
# file; submitting again with the same DIR redoes only the runs it had not committed.
set -euo pipefail

die() { echo "batch.sbatch: $*" >&2; exit 2; }

[ $# -ge 2 ] || die "usage: sbatch --array=1-N batch.sbatch BATCH.yaml DIR [N [OPTION...]]"
batch=$1
dir=$2
shift 2
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "not an array task (submit with sbatch --array=1-N)"
index=$SLURM_ARRAY_TASK_ID
if [ $# -ge 1 ]; then
  shards=$1
  shift
else
  # Only a whole 1-N array tells N; a partial one (a resubmission) would shard wrongly.
  [ "${SLURM_ARRAY_TASK_MIN:-}" = 1 ] && [ "${SLURM_ARRAY_TASK_MAX:-}" = "${SLURM_ARRAY_TASK_COUNT:-}" ] \
    || die "the array is not 1-N (min ${SLURM_ARRAY_TASK_MIN:-?}, max ${SLURM_ARRAY_TASK_MAX:-?}, count ${SLURM_ARRAY_TASK_COUNT:-?}): pass N after DIR"
  shards=$SLURM_ARRAY_TASK_COUNT
fi
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || die "N must be a positive integer, not '$shards'"
[ "$index" -ge 1 ] && [ "$index" -le "$shards" ] || die "array task $index is outside 1..$shards"
[ -f "$batch" ] || die "no batch file $batch"

safeplan=${SAFEPLAN:-$(command -v safeplan || true)}
[ -n "$safeplan" ] && [ -x "$safeplan" ] || die "no safeplan binary (set SAFEPLAN to its absolute path)"

cpus=${SLURM_CPUS_PER_TASK:-${SLURM_CPUS_ON_NODE:-1}}
# safeplan's own default counts the node's cores, not the task's share of them.
threads=$(sed -n -E 's/^threads:[[:space:]]*([0-9]+).*/\1/p' "$batch" | head -n 1)
threads=${threads:-1}
[ "$threads" -ge 1 ] || threads=1
workers=${SAFEPLAN_WORKERS:-$(( cpus / threads > 0 ? cpus / threads : 1 ))}

mkdir -p "$dir/shards"
status="$dir/shards/$index.exit"
rm -f "$status"
echo "batch.sbatch: shard $index/$shards on $(hostname -s), $cpus CPUs, $workers workers: $safeplan batch $batch --out $dir/shards/$index"
rc=0
"$safeplan" batch "$batch" --out "$dir/shards/$index" --shard "$index/$shards" --workers "$workers" "$@" || rc=$?
# Written only now and atomically, so the merge job never reads a half-written status.
echo "$rc" >"$status.tmp"
mv "$status.tmp" "$status"
echo "batch.sbatch: shard $index/$shards exit status $rc"
exit "$rc"
