#!/bin/bash
# A slimo campaign as a Slurm job array: array task I of N runs shard I/N of the campaign.
# The same script for any cluster; what it runs is in the environment:
#   SLIMO     the slimo binary (reachable from every node)
#   CAMPAIGN  the campaign's flags, as for one process (without --shard, --out, --jobs)
#   OUT       a folder every node writes to: shard-I.csv and its description go there
# Submit, then merge once every task is done (README "Robustness campaigns"):
#   export SLIMO=$PWD/build/bin/slimo OUT=$PWD/campaign CAMPAIGN="--draw T_m=normal:0.278:0.03 --samples 10000"
#   job=$(sbatch --parsable --array=1-16 campaign/slurm/campaign.sbatch)
#   sbatch --dependency=afterok:$job --wrap "$SLIMO campaign --merge $OUT/shard-*.csv --out $OUT/all.csv"
#SBATCH --job-name=slimo-campaign
#SBATCH --cpus-per-task=1
#SBATCH --output=slimo-campaign-%A_%a.log
set -euo pipefail
: "${SLIMO:?set SLIMO to the slimo binary}" "${OUT:?set OUT to the shards folder}"
: "${CAMPAIGN:?set CAMPAIGN to the campaign flags}"
: "${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=1-N}"
# Shard I of N from the array's range (--array=1-N, or a range with a step such as 0-30:2); a
# list of ids would leave shards out, which the merge then names.
step=${SLURM_ARRAY_TASK_STEP:-1}
index=$(((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / step + 1))
count=$(((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN) / step + 1))
mkdir -p "$OUT"
# shellcheck disable=SC2086  # CAMPAIGN is a list of flags
exec "$SLIMO" campaign $CAMPAIGN --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$index/$count" \
  --out "$OUT/shard-$index.csv"
