#!/bin/bash
# Abbeel & Ng 2004 Fig. 3 and Fig. 4 (`apprentice reproduce abbeel-ng`) as a Slurm job array: one
# task per shard, then a merge job that starts when every shard has finished (docs/sweeps.md).
#
#   sbatch scripts/slurm/reproduce-array.sh                 # 8 shards (the --array line below)
#   sbatch --array=1-40 scripts/slurm/reproduce-array.sh    # one world per task for --runs 40
#
# Slurm does the scheduling; each array task runs shard $SLURM_ARRAY_TASK_ID of
# $SLURM_ARRAY_TASK_COUNT and writes out/abbeel-ng/shard-K/. The last lines submit the merge once,
# from the first task, with --dependency=afterok on the whole array, so it runs only if every shard
# succeeded. Change ARGS (the sweep) and OUT here; every shard and the merge must see the same ARGS.
#
#SBATCH --job-name=abbeel-ng
#SBATCH --array=1-8
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=02:00:00
#SBATCH --output=slurm-%A_%a.out

set -euo pipefail
APPRENTICE=${APPRENTICE:-apprentice}  # the executable, e.g. $HOME/apprentice/build/apprentice
ARGS=${ARGS:-"--size 128 --macro 16 --runs 40 --iterations 30 --fig4-runs 20"}
OUT=${OUT:-out/abbeel-ng}

K=$SLURM_ARRAY_TASK_ID
N=$SLURM_ARRAY_TASK_COUNT
# shellcheck disable=SC2086  # ARGS is a list of options
"$APPRENTICE" reproduce abbeel-ng $ARGS --shard "$K/$N" --out "$OUT/shard-$K"

if [ "$K" = "${SLURM_ARRAY_TASK_MIN:-1}" ]; then
  SHARDS=$(for k in $(seq 1 "$N"); do printf '%s ' "$OUT/shard-$k"; done)
  sbatch --job-name=abbeel-ng-merge --dependency="afterok:$SLURM_ARRAY_JOB_ID" --time=00:10:00 --mem=2G \
    --output="slurm-%j-merge.out" --wrap="'$APPRENTICE' merge --out '$OUT/merged' $SHARDS"
fi
