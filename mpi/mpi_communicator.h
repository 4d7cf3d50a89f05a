// The MPI job (Open MPI, MPICH, Slurm's srun): the one place choreo calls MPI.
#pragma once

#include <memory>

#include "core/communicator.h"

namespace choreo::mpi {

// True when this process was started by an MPI launcher (mpirun, mpiexec, srun with PMI/PMIx).
// Without one, choreo never initialises MPI, so a plain `choreo` neither slows down nor prints.
bool LaunchedByMpi();

// Initialises MPI (funneled: only the creating thread calls it) and wraps MPI_COMM_WORLD;
// finalises it when destroyed.
std::unique_ptr<Communicator> MakeMpiCommunicator();

}  // namespace choreo::mpi
