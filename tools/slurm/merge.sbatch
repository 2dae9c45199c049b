#!/usr/bin/env bash
#SBATCH --job-name=safeplan-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
# Merges the shards of tools/slurm/batch.sbatch into DIR (tools/slurm/submit queues it
# with --dependency=afterany on the array):
#   sbatch [--dependency=afterany:ARRAY] tools/slurm/merge.sbatch DIR N
# afterany rather than afterok: a shard whose batch recorded failed runs exits 1 and its
# results are still complete and worth merging; afterok would leave this job pending
# forever. So the check is here: every shard 1..N must have left DIR/shards/I.exit holding
# 0 or 1 (a missing file: the task was stopped, did not start, or its node failed).
# Exit status: 0 merged and every shard exited 0; 1 merged but some runs failed, or not
# merged because a shard did not complete (each is named); 2 bad usage.
set -euo pipefail

die() { echo "merge.sbatch: $*" >&2; exit 2; }

[ $# -eq 2 ] || die "usage: sbatch merge.sbatch DIR N"
dir=$1
shards=$2
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || die "N must be a positive integer, not '$shards'"
safeplan=${SAFEPLAN:-$(command -v safeplan || true)}
[ -n "$safeplan" ] && [ -x "$safeplan" ] || die "no safeplan binary (set SAFEPLAN to its absolute path)"

bad=()
failed_runs=()
inputs=()
for i in $(seq 1 "$shards"); do
  f="$dir/shards/$i.exit"
  if [ ! -f "$f" ]; then
    bad+=("shard $i: no exit status (stopped, not started, or its node failed; see $dir/logs)")
    continue
  fi
  rc=$(cat "$f")
  case "$rc" in
    0) ;;
    1) failed_runs+=("$i") ;;
    *) bad+=("shard $i: safeplan batch exited $rc") ;;
  esac
  inputs+=("$dir/shards/$i")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "merge.sbatch: not merging, ${#bad[@]} of $shards shards did not complete:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "merge.sbatch: fix the cause and submit again with the same --out: each shard redoes only the runs it has not committed" >&2
  exit 1
fi

echo "merge.sbatch: $safeplan batch merge ${inputs[*]} --out $dir"
"$safeplan" batch merge "${inputs[@]}" --out "$dir"
echo "merge.sbatch: merged $shards shards into $dir/results.db"
if [ ${#failed_runs[@]} -gt 0 ]; then
  echo "merge.sbatch: shards ${failed_runs[*]} recorded failed runs (status 'failed' in safeplan_runs)" >&2
  exit 1
fi
