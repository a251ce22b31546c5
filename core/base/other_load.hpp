// Other processes' use of the cores: the busy time of all cores (/proc/stat, a virtual
// machine's steal time included) less this process's own CPU time, over the wall time between.
// The machine probe, the timed step of a model and the stepping team's size read it: on 2 cores
// shared with another 2-thread run a team of 2 stepped 11x slower than alone (docs/performance.md).
#pragma once
#include <chrono>

namespace propice {

class OtherLoadMeter {
 public:
  OtherLoadMeter();
  // The mean cores other processes kept busy since construction (or the last restart);
  // < 0 where /proc/stat cannot be read or no time has passed.
  double otherBusyCores() const;
  // Seconds since construction or the last restart.
  double elapsed_s() const;
  void restart();

 private:
  std::chrono::steady_clock::time_point start_;
  double busy_ = -1, own_ = 0;
};

}  // namespace propice
