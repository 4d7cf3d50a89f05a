#include "cli/job.h"

#include <cstdio>

#ifdef CHOREO_MPI
#include "mpi/mpi_communicator.h"
#endif

namespace choreo::cli {

std::unique_ptr<CommunicatorScope> JoinJob() {
#ifdef CHOREO_MPI
  if (mpi::LaunchedByMpi()) {
    const RankPhase phase("MPI_Init");  // printed once the scope is installed: names the rank
    return std::make_unique<CommunicatorScope>(mpi::MakeMpiCommunicator());
  }
#endif
  return nullptr;
}

int FailJob(const std::string& message, int code) {
  if (World().size() > 1) World().Abort(message, code);
  std::fprintf(stderr, "choreo: %s\n", message.c_str());
  return code;
}

}  // namespace choreo::cli
