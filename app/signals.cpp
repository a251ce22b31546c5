// A signal handler can only touch a lock-free atomic; this flag is the process's one piece
// of global state, and it lives only here.
#include "app/signals.hpp"

#include <atomic>
#include <csignal>
#include <cstdlib>

namespace propice::app {

namespace {
std::atomic<int> stopSignals{0};
void onSignal(int) {
  if (stopSignals.fetch_add(1) >= 1) std::_Exit(130);
}
}  // namespace

void installStopHandler() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
}

bool stopRequested() {
  return stopSignals.load() > 0;
}

}  // namespace propice::app
