#!/usr/bin/env bash
# railwear-merge.sbatch: merges the N shard folders of railwear-shards.sbatch into one report.
#
# Runs
#     railwear merge OUT/shard-1 ... OUT/shard-N --out MERGED
# MERGED defaults to OUT/merged. The report is the one a single `railwear run` with the same
# scenario, seed and samples writes, byte for byte (except the shard line of summary.md,
# "merged" instead of "1/1"). Every OUT/shard-K/partial.json must exist: a missing shard is
# an error here (railwear merge itself would list its samples as not run).
#
# Usually queued by scripts/slurm/submit behind the array (--dependency=afterok:<array job>).
# By hand:
#     sbatch --dependency=afterok:<array job id> railwear-merge.sbatch OUT N [MERGED]
#
# Arguments (each falls back to an environment variable when not given):
#   OUT      the shards' output folder (RAILWEAR_OUT)
#   N        number of shards (RAILWEAR_SHARDS)
#   MERGED   merged report folder (RAILWEAR_MERGED; default OUT/merged)
# Environment:
#   RAILWEAR_BIN        railwear binary (default: `railwear` on PATH)
#   RAILWEAR_OVERWRITE  1: replace an existing MERGED folder (railwear refuses otherwise)
#
# The merge reads N small JSON files and writes the tables: one CPU and little memory.
#SBATCH --job-name=railwear-merge
#SBATCH --cpus-per-task=1
#SBATCH --ntasks=1
#SBATCH --nodes=1
#SBATCH --output=railwear-merge-%j.out

set -euo pipefail

fail() {
    echo "railwear-merge: error: $*" >&2
    exit 2
}

out=${1:-${RAILWEAR_OUT:-}}
shards=${2:-${RAILWEAR_SHARDS:-}}
bin=${RAILWEAR_BIN:-railwear}
[ -n "$out" ] || fail "no output folder: give OUT N [MERGED] as arguments (or set RAILWEAR_OUT)"
[ -n "$shards" ] || fail "no shard count: give OUT N [MERGED] as arguments (or set RAILWEAR_SHARDS)"
[[ "$shards" =~ ^[1-9][0-9]{0,5}$ ]] || fail "shard count N must be a whole number from 1 to 999999, got '$shards'"
merged=${3:-${RAILWEAR_MERGED:-$out/merged}}
command -v "$bin" >/dev/null 2>&1 || fail "railwear binary '$bin' not found or not executable (set RAILWEAR_BIN)"

dirs=()
missing=()
for ((k = 1; k <= shards; k++)); do
    dirs+=("$out/shard-$k")
    [ -f "$out/shard-$k/partial.json" ] || missing+=("$k")
done
if [ ${#missing[@]} -gt 0 ]; then
    fail "${#missing[@]} of $shards shards have no partial.json under $out (shard ${missing[*]}); did their array tasks fail? Rerun them with sbatch --array=$(
        IFS=,
        echo "${missing[*]}"
    ) railwear-shards.sbatch ..."
fi
overwrite=()
[ "${RAILWEAR_OVERWRITE:-0}" = 1 ] && overwrite=(--overwrite)

cmd=("$bin" merge "${dirs[@]}" --out "$merged" "${overwrite[@]+"${overwrite[@]}"}")
echo "railwear-merge: job ${SLURM_JOB_ID:-?} on $(uname -n), $(date -u +%FT%TZ)"
echo "railwear-merge: $bin merge $out/shard-{1..$shards} --out $merged ${overwrite[*]+"${overwrite[*]}"}"
start=$SECONDS
status=0
"${cmd[@]}" || status=$?
echo "railwear-merge: exited with $status after $((SECONDS - start)) s"
exit "$status"
