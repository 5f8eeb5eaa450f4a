#!/bin/bash
# One run of a learning program per Slurm array task; the array index is the
# seed. Produces the layout of aegsbfn-runs: RUNS/<method>/seed-NNN.
#
#   sbatch --array=0-19 examples/tools/slurm_array.sh aegsbfn-standup ae
#   sbatch --array=0-19 examples/tools/slurm_array.sh aegsbfn-standup a
#   sbatch --array=0-99 examples/tools/slurm_array.sh aegsbfn-stamping ae   # the paper's Fig. 14
#   # afterwards, from the folders alone:
#   build/examples/tools/aegsbfn-aggregate runs/aegsbfn-standup
#   build/examples/tools/aegsbfn-plot runs/aegsbfn-standup --out figures/standup
#
# Arguments: PROGRAM (aegsbfn-standup, aegsbfn-stamping, ...; default
# aegsbfn-standup), METHOD (ae|a|none, default ae), then any flags of the
# program. Environment: AEGSBFN_BUILD (default build), AEGSBFN_RUNS (default
# runs/PROGRAM).
#SBATCH --job-name=aegsbfn
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
program="${1:-aegsbfn-standup}"
method="${2:-ae}"
shift 2 || shift $# || true
seed="${SLURM_ARRAY_TASK_ID:?run this with sbatch --array=...}"
build="${AEGSBFN_BUILD:-build}"
runs="${AEGSBFN_RUNS:-runs/$program}"
case "$program" in
  aegsbfn-standup) exe="$build/examples/standup/$program" ;;
  aegsbfn-stamping) exe="$build/examples/stamping/$program" ;;
  */*) exe="$program" ;;
  *) exe="$build/examples/classic/$program" ;;
esac
dir="$(printf '%s/%s/seed-%03d' "$runs" "$method" "$seed")"
mkdir -p "$(dirname "$dir")"
if [ -f "$dir/summary.json" ]; then
  echo "$dir is done"; exit 0
elif compgen -G "$dir/checkpoints/checkpoint-[0-9]*.aegc" > /dev/null; then
  # A requeued job continues from its newest checkpoint that validates
  # (damaged ones are skipped and named; checkpoint-best.aegc is never taken).
  exec "$exe" --growth "$method" --seed "$seed" --out "$dir" \
    --config "$dir/config.yaml" --resume latest --checkpoint-every 100 "$@"
else
  rm -rf "$dir"
  exec "$exe" --growth "$method" --seed "$seed" --out "$dir" --checkpoint-every 100 "$@"
fi
