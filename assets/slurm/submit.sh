#!/usr/bin/env bash
# Submits a vortex-apf study as a Slurm job array of N tasks plus the merge job that runs once
# all of them have succeeded:
#
#   assets/slurm/submit.sh N SHARDS OUT COMMAND [ARGS...]
#   assets/slurm/submit.sh 4 arena-shards arena movingai \
#       tests/data/maps/movingai_arena/arena.map tests/data/maps/movingai_arena/arena.map.scen
#
# COMMAND is `sweep` (with or without --moving) or `movingai` with its arguments (not --shard
# or --out-dir). Relative
# paths are read from the folder you submit from, where the jobs run and write their logs.
# VORTEX_APF names the binary (default: vortex-apf on PATH). Partition, account, time limit and
# the like come from sbatch's own variables (SBATCH_PARTITION, SBATCH_ACCOUNT,
# SBATCH_TIMELIMIT, ...). Prints the two job ids, the array's first.
set -euo pipefail
if [ $# -lt 4 ] || ! [[ $1 =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: $0 N SHARDS OUT COMMAND [ARGS...]   (N: the number of array tasks, at least 1)" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
tasks=$1 shards=$2 out=$3
shift 3
array=$(sbatch --parsable --array="0-$((tasks - 1))" "$here/study.sbatch" "$shards" "$@")
array=${array%%;*} # --parsable adds ";cluster" where there are several clusters
merge=$(sbatch --parsable --dependency="afterok:$array" "$here/merge.sbatch" "$shards" "$out")
merge=${merge%%;*}
echo "$array"
echo "$merge"
echo "job array $array: $tasks tasks writing $shards; job $merge merges them into $out once all succeed" >&2
