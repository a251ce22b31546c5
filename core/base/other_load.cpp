// /proc/stat's busy jiffies against getrusage's own CPU time.
#include "core/base/other_load.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

namespace propice {

namespace {

// The busy time of all cores since boot (/proc/stat's first line: user, nice, system, irq,
// softirq and steal jiffies) in seconds; < 0 where there is no /proc/stat.
double machineBusy_s() {
  std::ifstream in("/proc/stat");
  std::string line;
  if (!std::getline(in, line) || line.rfind("cpu ", 0) != 0) return -1;
  std::istringstream fields(line.substr(4));
  double user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
  if (!(fields >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal)) return -1;
  const long tick = sysconf(_SC_CLK_TCK);
  return tick > 0 ? (user + nice + system + irq + softirq + steal) / static_cast<double>(tick) : -1;
}

// This process's CPU time, all threads, in seconds.
double ownCpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return seconds(u.ru_utime) + seconds(u.ru_stime);
}

}  // namespace

OtherLoadMeter::OtherLoadMeter() {
  restart();
}

void OtherLoadMeter::restart() {
  start_ = std::chrono::steady_clock::now();
  busy_ = machineBusy_s();
  own_ = ownCpu_s();
}

double OtherLoadMeter::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double OtherLoadMeter::otherBusyCores() const {
  const double busy = machineBusy_s(), elapsed = elapsed_s();
  if (busy_ < 0 || busy < 0 || !(elapsed > 0)) return -1;
  return std::max(0.0, ((busy - busy_) - (ownCpu_s() - own_)) / elapsed);
}

}  // namespace propice
