// The stepping team's size, fitted while a run steps to the cores other processes leave free.
//
// A team waits at every barrier of a step for its slowest thread. On cores shared with another
// busy process a thread is descheduled for a time slice of a few milliseconds at a time, and
// the whole team waits it out at the next barrier: on the 2-core machine of docs/performance.md
// two default-scene runs side by side at 2 threads each had done a third of their run after
// 221 s (23.4 s alone), where at 1 thread each they took 31.8 s. So while other processes keep a
// core busy the team steps with one thread fewer, and it grows back once they stop.
#pragma once
#include <cstdint>
#include <vector>

#include "core/base/other_load.hpp"

namespace propice {

class TeamFit {
 public:
  // `planned`: the plan's threads, the most the team takes; `cores`: the cores of the machine.
  TeamFit(int planned, int cores);
  // The size for the next window, from the cores other processes kept busy over the last one
  // (< 0: not known, the size is kept). Shrinks at once; grows only after kGrowWindows windows
  // in a row with room, so that a load that comes and goes does not resize the team each time.
  int update(double otherBusyCores);

  // A core another process keeps busy more than this share of the time is taken as busy.
  static constexpr double kBusyCoreShare = 0.5;
  static constexpr int kGrowWindows = 2;

 private:
  int planned_, cores_, size_;
  int roomyWindows_ = 0;
};

// The stepping thread's team: `planned` OpenMP threads on the calling thread, and with `fit` a
// TeamFit fed with the other processes' load every kWindow_s of stepping. Call afterStep() on
// the stepping thread after each step (the worker and a study's runs do).
class SteppingTeam {
 public:
  SteppingTeam(int planned, bool fit);
  void afterStep();
  // Steps taken at each team size (index: threads, 0 unused).
  const std::vector<std::uint64_t>& stepsBySize() const { return stepsBySize_; }

  static constexpr double kWindow_s = 0.5;

 private:
  bool fit_;
  int size_;
  TeamFit teamFit_;
  OtherLoadMeter otherLoad_;
  std::vector<std::uint64_t> stepsBySize_;
};

}  // namespace propice
