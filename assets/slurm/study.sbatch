#!/usr/bin/env bash
# One task of a vortex-apf study split over a Slurm job array: array task K of N runs shard K/N
# of the study and writes SHARDS/shard-K-of-N.json (atomically, so a requeued or retried task
# simply replaces its file). submit.sh submits it together with the merge job; by hand:
#
#   sbatch --array=0-3 study.sbatch SHARDS movingai arena.map arena.map.scen
#
# Arguments: the shard folder, then the study command and its own arguments, without --shard
# and --out-dir (this script adds them). The folder must be one every node can write (the
# cluster's shared file system); nothing else is shared between the tasks.
#SBATCH --job-name=vortex-apf-study
#SBATCH --output=vortex-apf-study-%A_%a.out
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-N study.sbatch SHARDS COMMAND [ARGS...]" >&2
  exit 2
fi
shards=$1
shift
# The planner runs on the CPU (the f64 model) over rayon's threads: as many as the CPUs Slurm
# gave this task (--cpus-per-task), not every core of the node it shares with other tasks.
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
exec "${VORTEX_APF:-vortex-apf}" "$@" --shard auto --out-dir "$shards"
