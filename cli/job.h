// The job `choreo` runs in: one process, or the ranks of an MPI job when started by mpirun or
// srun (built with CHOREO_MPI). The one place the CLI chooses a communicator.
#pragma once

#include <memory>

#include "core/communicator.h"

namespace choreo::cli {

// Installs the MPI communicator as World() when launched by an MPI launcher; null otherwise.
std::unique_ptr<CommunicatorScope> JoinJob();

// Ends a failed run: exit code `code` for a single process; under MPI, every rank stops with
// `message` naming the failing rank.
int FailJob(const std::string& message, int code);

}  // namespace choreo::cli
