// Giving back a thread's OpenMP team: OpenMP 5.0's soft pause of the host device.
#include "core/base/thread_team.hpp"

#include <omp.h>

namespace propice {

void releaseThisThreadsTeam() {
  // A soft pause frees the calling thread's pool (its team threads end); a later parallel
  // region starts a new one. It refuses (and changes nothing) inside a parallel region.
  if (omp_in_parallel()) return;
  omp_pause_resource_all(omp_pause_soft);
}

}  // namespace propice
