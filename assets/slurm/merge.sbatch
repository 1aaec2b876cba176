#!/usr/bin/env bash
# The merge job of a sharded vortex-apf study: once every array task has succeeded
# (submit.sh chains it with --dependency=afterok), it checks that the shard folder holds every
# shard of one study, once, and writes runs.csv, summary.md and success.png to OUT: the files
# the unsharded run writes.
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID merge.sbatch SHARDS OUT
#
# success.png is drawn with wgpu: on the node's GPU when it has one (ask for it with, say,
# --gres=gpu:1 where your cluster names GPUs so), else on Mesa's software adapter on the CPU;
# with no adapter at all the tables are still written and the chart is skipped with a warning.
#SBATCH --job-name=vortex-apf-merge
#SBATCH --output=vortex-apf-merge-%j.out
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: sbatch merge.sbatch SHARDS OUT" >&2
  exit 2
fi
exec "${VORTEX_APF:-vortex-apf}" merge "$1" --out-dir "$2"
