#!/bin/bash
# One stand-up run per Slurm array task; the array index is the seed.
# Produces the same layout as aegsbfn-standup-runs: RUNS/<method>/seed-NNN.
#
#   sbatch --array=0-19 examples/standup/slurm_array.sh ae
#   sbatch --array=0-19 examples/standup/slurm_array.sh a
#   # afterwards, from the folders alone:
#   build/examples/tools/aegsbfn-aggregate runs/standup
#   build/examples/tools/aegsbfn-plot runs/standup --out figures/standup
#
# Arguments: METHOD (ae|a|none, default ae), then any aegsbfn-standup flags.
# Environment: AEGSBFN_BUILD (default build), AEGSBFN_RUNS (default runs/standup).
#SBATCH --job-name=aegsbfn-standup
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
method="${1:-ae}"
shift || true
seed="${SLURM_ARRAY_TASK_ID:?run this with sbatch --array=...}"
build="${AEGSBFN_BUILD:-build}"
runs="${AEGSBFN_RUNS:-runs/standup}"
dir="$(printf '%s/%s/seed-%03d' "$runs" "$method" "$seed")"
mkdir -p "$(dirname "$dir")"
if [ -f "$dir/summary.json" ]; then
  echo "$dir is done"; exit 0
elif compgen -G "$dir/checkpoints/checkpoint-[0-9]*.aegc" > /dev/null; then
  # A requeued job continues from its newest checkpoint that validates
  # (damaged ones are skipped and named; checkpoint-best.aegc is never taken).
  exec "$build/examples/standup/aegsbfn-standup" --growth "$method" --seed "$seed" --out "$dir" \
    --config "$dir/config.yaml" --resume latest --checkpoint-every 100 "$@"
else
  rm -rf "$dir"
  exec "$build/examples/standup/aegsbfn-standup" --growth "$method" --seed "$seed" --out "$dir" \
    --checkpoint-every 100 "$@"
fi
