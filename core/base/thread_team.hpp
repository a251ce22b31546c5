// Giving back the OpenMP team threads a thread holds, so that the stepping thread's team is
// the process's only one.
#pragma once

namespace propice {

// libgomp keeps a pool of team threads for every thread that has opened a parallel region,
// alive until that thread ends. When the process holds more team threads than the machine has
// cores, libgomp cuts the spin at every barrier from about 300 000 iterations to about 1 000,
// and then each fork and join of the stepping team sleeps and wakes through the kernel: on the
// 2-core machine of docs/performance.md that was 22 % of the default scene's time, because the
// initial forces (computed where the model was built) had left a second team behind. Parallel
// work done away from the stepping thread (initial state, machine probe) ends with this call.
// A thread inside a parallel region keeps its team (the call does nothing there).
void releaseThisThreadsTeam();

}  // namespace propice
