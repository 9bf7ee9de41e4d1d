// The MPI back end of a demcal built without MPI (DEMCAL_MPI off or MPI not found): --mpi is
// refused with a message that says how to get it. runner/CMakeLists.txt builds this file
// instead of runner/mpi/ in that case.
#include <ostream>

#include "runner/mpi_backend.h"

namespace demcal::runner {

bool mpi_built() { return false; }

int run_with_mpi(const MpiSettings&, const solver::ScenarioRegistry&, const std::function<int(MpiCluster&)>&,
                 std::ostream& log) {
  log << "demcal: --mpi: this demcal was built without MPI (install libopenmpi-dev and configure with "
         "-DDEMCAL_MPI=ON)\n";
  return 2;
}

}  // namespace demcal::runner
