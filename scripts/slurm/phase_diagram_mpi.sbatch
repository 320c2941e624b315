#!/bin/bash
# One MPI job: the phase diagram's sweeps spread over every rank; rank 0 writes the table and the map.
# Submit from the repository root: sbatch scripts/slurm/phase_diagram_mpi.sbatch
# Each rank runs its sweeps on --cpus-per-task threads (shaker uses the cores it is given: --jobs).
#SBATCH --job-name=shaker-phase
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=8
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=shaker-phase-%j.log
set -euo pipefail
module load openmpi 2>/dev/null || true   # site-specific: the MPI that shaker was built against

# A 6 x 6 grid with 4 seeds: 144 sweeps, about 4.5 sweeps per rank. --out must be on a filesystem every node
# sees (home or scratch): each rank writes its own sweeps' point directories there.
srun --cpu-bind=cores ./build/release/shaker phase-diagram default \
  --rho 0.15,0.25,0.35,0.463,0.55,0.65 --nu 25,35,50,70,100,140 --seeds 1,2,3,4 \
  --jobs "${SLURM_CPUS_PER_TASK}" --out "phase-diagram-${SLURM_JOB_ID}"
