#!/usr/bin/env bash
# An example Slurm batch script: one study on 4 nodes, rank 0 plus one worker rank per core.
# Submit the study first (on the login node, into a database on a file system rank 0's node
# can write: only rank 0 opens it), then:   sbatch scripts/slurm-example.sh 1
# Read docs/scaling.md for the choice of ranks and threads.
#SBATCH --job-name=demcal-study
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=32        # one worker rank per core ...
#SBATCH --cpus-per-task=1           # ... with one solver thread each (many points)
#SBATCH --time=12:00:00
#SBATCH --output=demcal-%j.log
# For a few big points instead: --ntasks-per-node=1 --cpus-per-task=32, and
#   srun ... demcal run --mpi --threads 32
set -euo pipefail
study=${1:?usage: sbatch scripts/slurm-example.sh STUDY_ID}
export DEMCAL_DB=${DEMCAL_DB:-$HOME/demcal/studies.db}
# Rank 0 is one of the tasks above: it keeps a core's slot but uses little of it (it waits on
# messages and commits results; docs/scaling.md measures how little).
# --mpi=pmix: how srun starts OpenMPI's ranks (Debian's OpenMPI is built with PMIx); a site
# without it runs   mpirun demcal run --mpi ...   inside the allocation instead.
# --kill-on-bad-exit=0: a worker rank that dies does not end the job; rank 0 takes its points
# back (after --mpi-timeout) and goes on with the others. If rank 0 itself is killed (time
# limit), the points it had out go back to the queue: a later job resumes the study.
srun --mpi=pmix --kill-on-bad-exit=0 demcal run --mpi --study "$study" --mpi-timeout 120
demcal status "$study"
