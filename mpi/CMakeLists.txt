# The MPI communicator (core/communicator.h): the only code that includes <mpi.h>. Built when
# CHOREO_MPI is on; the CLI then installs it when started by mpirun or srun.
choreo_library(choreo_mpi)
target_link_libraries(choreo_mpi ${CHOREO_LIBRARY_SCOPE} choreo_core MPI::MPI_C)
# The C API only: Open MPI's deprecated C++ bindings would need libmpi_cxx.
target_compile_definitions(choreo_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
