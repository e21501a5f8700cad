#!/usr/bin/env bash
# railwear-shards.sbatch: one shard of a railwear Monte Carlo forecast per Slurm array task.
#
# Task K of an array 1..N runs
#     railwear run SCENARIO --shard K/N --out OUT/shard-K --quiet --threads <cpus-per-task> [RUN_ARGS]
# and leaves OUT/shard-K/partial.json; railwear-merge.sbatch (or `railwear merge`) then folds
# the N shard folders into the report a single run gives (same bytes, except the shard line
# of summary.md). Sample i belongs to shard (i mod N) + 1, so the shards share the work evenly
# whatever the sample count; the same seed gives the same bytes for any N.
#
# Usually submitted by scripts/slurm/submit, which also queues the merge. By hand:
#     sbatch --array=1-N --cpus-per-task=T [--partition=... --time=...] \
#         railwear-shards.sbatch SCENARIO N OUT [RUN_ARGS...]
# e.g.
#     sbatch --array=1-8 --cpus-per-task=4 railwear-shards.sbatch \
#         networks/default_scenario.toml 8 /scratch/$USER/default --samples 400 --seed 1
#
# Arguments (each falls back to an environment variable when not given):
#   SCENARIO     scenario file (RAILWEAR_SCENARIO); an absolute path is safest, a relative
#                one is read from the job's working folder (sbatch: the submission folder)
#   N            number of shards, the array must cover 1..N (RAILWEAR_SHARDS)
#   OUT          output folder; the shard goes to OUT/shard-K (RAILWEAR_OUT)
#   RUN_ARGS     further `railwear run` options, e.g. --samples 400 --seed 1
#                (RAILWEAR_RUN_ARGS, split at blanks, when no RUN_ARGS are given)
# Environment:
#   RAILWEAR_BIN        railwear binary (default: `railwear` on PATH); it and the scenario
#                       must be readable on the compute nodes (a shared file system)
#   RAILWEAR_OVERWRITE  1: replace an existing OUT/shard-K (railwear refuses otherwise)
# Threads: --threads is the task's --cpus-per-task (SLURM_CPUS_PER_TASK, 1 when not set),
# unless RUN_ARGS name --threads themselves.
#
# The #SBATCH lines below are defaults; options on the sbatch command line override them.
#SBATCH --job-name=railwear-shards
#SBATCH --cpus-per-task=1
#SBATCH --ntasks=1
#SBATCH --nodes=1
#SBATCH --output=railwear-shards-%A_%a.out

set -euo pipefail

fail() {
    echo "railwear-shards: error: $*" >&2
    exit 2
}

scenario=${1:-${RAILWEAR_SCENARIO:-}}
shards=${2:-${RAILWEAR_SHARDS:-}}
out=${3:-${RAILWEAR_OUT:-}}
if [ $# -gt 3 ]; then
    run_args=("${@:4}")
else
    # Word splitting of the variable is intended: "--samples 400 --seed 1".
    # shellcheck disable=SC2206
    run_args=(${RAILWEAR_RUN_ARGS:-})
fi
bin=${RAILWEAR_BIN:-railwear}

[ -n "$scenario" ] || fail "no scenario: give SCENARIO N OUT as arguments (or set RAILWEAR_SCENARIO)"
[ -n "$shards" ] || fail "no shard count: give SCENARIO N OUT as arguments (or set RAILWEAR_SHARDS)"
[ -n "$out" ] || fail "no output folder: give SCENARIO N OUT as arguments (or set RAILWEAR_OUT)"
[[ "$shards" =~ ^[1-9][0-9]{0,5}$ ]] || fail "shard count N must be a whole number from 1 to 999999, got '$shards'"
task=${SLURM_ARRAY_TASK_ID:-}
[ -n "$task" ] || fail "SLURM_ARRAY_TASK_ID is not set: submit this script as a job array, sbatch --array=1-$shards ..."
if ! [[ "$task" =~ ^[0-9]+$ ]] || [ "$task" -lt 1 ] || [ "$task" -gt "$shards" ]; then
    fail "array task $task is outside 1..$shards: submit with --array=1-$shards"
fi
[ -f "$scenario" ] || fail "scenario file '$scenario' not found (working folder $(pwd))"
command -v "$bin" >/dev/null 2>&1 || fail "railwear binary '$bin' not found or not executable (set RAILWEAR_BIN)"

threads=()
has_threads=0
for a in "${run_args[@]+"${run_args[@]}"}"; do
    case "$a" in --threads | --threads=*) has_threads=1 ;; esac
done
[ "$has_threads" = 1 ] || threads=(--threads "${SLURM_CPUS_PER_TASK:-1}")
overwrite=()
[ "${RAILWEAR_OVERWRITE:-0}" = 1 ] && overwrite=(--overwrite)

mkdir -p "$out"
cmd=("$bin" run "$scenario" --shard "$task/$shards" --out "$out/shard-$task" --quiet
    "${threads[@]+"${threads[@]}"}" "${overwrite[@]+"${overwrite[@]}"}"
    "${run_args[@]+"${run_args[@]}"}")
echo "railwear-shards: job ${SLURM_ARRAY_JOB_ID:-?}_$task on $(uname -n), $(date -u +%FT%TZ)"
echo "railwear-shards: ${cmd[*]}"
start=$SECONDS
status=0
"${cmd[@]}" || status=$?
echo "railwear-shards: shard $task/$shards exited with $status after $((SECONDS - start)) s"
exit "$status"
