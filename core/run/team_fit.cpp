// The team size: the planned threads, at most the cores others leave free.
#include "core/run/team_fit.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace propice {

TeamFit::TeamFit(int planned, int cores)
    : planned_(std::max(1, planned)), cores_(std::max(1, cores)), size_(planned_) {}

int TeamFit::update(double otherBusyCores) {
  if (otherBusyCores < 0) return size_;
  // The cores taken by others, each counted once its busy share passes kBusyCoreShare.
  const int taken = static_cast<int>(std::floor(otherBusyCores + (1 - kBusyCoreShare)));
  const int fits = std::clamp(cores_ - taken, 1, planned_);
  if (fits < size_) {
    size_ = fits;
    roomyWindows_ = 0;
  } else if (fits > size_) {
    if (++roomyWindows_ >= kGrowWindows) {
      size_ = fits;
      roomyWindows_ = 0;
    }
  } else {
    roomyWindows_ = 0;
  }
  return size_;
}

SteppingTeam::SteppingTeam(int planned, bool fit)
    : fit_(fit),
      size_(std::max(1, planned)),
      teamFit_(size_, omp_get_num_procs()),
      stepsBySize_(static_cast<std::size_t>(size_) + 1, 0) {
  omp_set_num_threads(size_);
}

void SteppingTeam::afterStep() {
  ++stepsBySize_[static_cast<std::size_t>(size_)];
  if (!fit_ || otherLoad_.elapsed_s() < kWindow_s) return;
  // A new size costs one rebuild of the kernel's per-thread scratch at the next step.
  const int size = teamFit_.update(otherLoad_.otherBusyCores());
  otherLoad_.restart();
  if (size != size_) {
    size_ = size;
    omp_set_num_threads(size_);
  }
}

}  // namespace propice
