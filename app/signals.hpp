// Ctrl-C handling: the first SIGINT/SIGTERM asks the run to stop cleanly (outputs stay
// valid); a second one ends the process at once.
#pragma once

namespace propice::app {

void installStopHandler();
bool stopRequested();

}  // namespace propice::app
