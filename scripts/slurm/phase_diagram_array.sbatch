#!/bin/bash
# The job-array alternative, without MPI: task K of P runs the sweeps k with k mod P = K (what rank K of an
# MPI job would run), each task a separate single-node process; a last job, started when all tasks have
# ended, collects their fits into the table and the map.
# Submit from the repository root:
#   jid=$(sbatch --parsable scripts/slurm/phase_diagram_array.sbatch)
#   sbatch --dependency=afterany:$jid --wrap "$(sed -n 's/^# collect: //p' scripts/slurm/phase_diagram_array.sbatch)"
# collect: ./build/release/shaker phase-diagram default --rho 0.15,0.25,0.35,0.463,0.55,0.65 --nu 25,35,50,70,100,140 --seeds 1,2,3,4 --out phase-diagram-array --collect
#SBATCH --job-name=shaker-phase-part
#SBATCH --array=0-35
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=shaker-phase-part-%A_%a.log
set -euo pipefail

./build/release/shaker phase-diagram default \
  --rho 0.15,0.25,0.35,0.463,0.55,0.65 --nu 25,35,50,70,100,140 --seeds 1,2,3,4 \
  --part "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" --jobs "${SLURM_CPUS_PER_TASK}" \
  --out phase-diagram-array
