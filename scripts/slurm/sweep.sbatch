#!/usr/bin/env bash
# One element of a sweep's job array: the plan's task of id SLURM_ARRAY_TASK_ID, with as many
# threads as Slurm gave the element. scripts/slurm/submit queues the array and the collect job
# that follows it; by hand:
#
#   n=$(lt3b sweep PLAN.toml --list | wc -l)
#   sbatch --array=0-$((n - 1))%K scripts/slurm/sweep.sbatch PLAN.toml DIR
#
# LT3B names the lt3b program (sbatch passes the submitting environment on); default: lt3b on
# PATH. Slurm runs a copy of this file from its spool, so it cannot find the repository itself.
#SBATCH --job-name=lt3b-sweep
#SBATCH --cpus-per-task=1
set -euo pipefail
if [[ $# -ne 2 || -z ${SLURM_ARRAY_TASK_ID:-} ]]; then
  echo "sweep.sbatch: usage: sbatch --array=0-(N-1)%K sweep.sbatch PLAN.toml DIR" >&2
  exit 2
fi
# exec: lt3b is the step's process, so scancel's SIGTERM reaches its runner, which stops the
# task's command and leaves the task to be run again.
exec "${LT3B:-lt3b}" sweep "$1" --out "$2" --task "$SLURM_ARRAY_TASK_ID" \
  --threads "${SLURM_CPUS_PER_TASK:-1}"
