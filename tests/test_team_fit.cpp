// The stepping team fitted to the cores other processes leave free (core/run/team_fit.hpp).
#include <gtest/gtest.h>
#include <omp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>
#include <vector>

#include "core/base/other_load.hpp"
#include "core/run/team_fit.hpp"
#include "core/run/worker.hpp"
#include "test_support.hpp"

namespace propice {
namespace {

TEST(TeamFit, ShrinksAtOnceWhenOthersKeepACoreBusy) {
  TeamFit fit(2, 2);
  EXPECT_EQ(fit.update(0.1), 2);
  EXPECT_EQ(fit.update(0.45), 2);  // under half a core: not taken
  EXPECT_EQ(fit.update(0.9), 1);   // one window is enough to shrink
  EXPECT_EQ(fit.update(1.9), 1);   // never below one thread
}

TEST(TeamFit, GrowsBackOnlyAfterWindowsInARowWithRoom) {
  TeamFit fit(4, 4);
  EXPECT_EQ(fit.update(2.0), 2);
  EXPECT_EQ(fit.update(0.0), 2);  // one window with room
  EXPECT_EQ(fit.update(2.0), 2);  // the load came back: the count starts again
  EXPECT_EQ(fit.update(0.0), 2);
  EXPECT_EQ(fit.update(0.0), 4);  // kGrowWindows in a row
  EXPECT_EQ(fit.update(1.0), 3);
}

TEST(TeamFit, KeepsThePlanWhereTheLoadIsNotKnownAndNeverExceedsIt) {
  TeamFit fit(2, 8);
  EXPECT_EQ(fit.update(-1), 2);
  EXPECT_EQ(fit.update(0), 2);
  EXPECT_EQ(fit.update(5.0), 2);  // 3 cores free: still the planned 2
  EXPECT_EQ(fit.update(7.0), 1);
  EXPECT_EQ(fit.update(-1), 1);  // not known: kept
}

// Child processes that spin until killed: other processes' load, as /proc/stat sees it.
class Spinners {
 public:
  explicit Spinners(int count) {
    for (int k = 0; k < count; ++k) {
      const pid_t pid = fork();
      if (pid == 0) {
        volatile unsigned long x = 0;
        for (;;) x = x + 1;
      }
      if (pid > 0) pids_.push_back(pid);
    }
  }
  ~Spinners() {
    for (pid_t pid : pids_) kill(pid, SIGKILL);
    for (pid_t pid : pids_) waitpid(pid, nullptr, 0);
  }
  std::size_t started() const { return pids_.size(); }

 private:
  std::vector<pid_t> pids_;
};

// A run whose plan chose 2 threads, on a machine whose every core another process keeps busy,
// steps part of its run with 1; told not to fit, it keeps 2 throughout.
TEST(TeamFit, AWorkerStepsWithFewerThreadsWhileOthersKeepTheCoresBusy) {
  const int cores = omp_get_num_procs();
  if (cores < 2) GTEST_SKIP() << "one core: no team to fit";
  {
    OtherLoadMeter probe;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (probe.otherBusyCores() < 0) GTEST_SKIP() << "no /proc/stat here";
  }
  const auto model = test::modelFromToml(test::miniMillingScene(""));
  auto stepsFor = [&](bool fit) {
    SnapshotQueue queue(1000000);
    WorkerOptions wo;
    wo.threads = 2;
    wo.fitTeamToFreeCores = fit;
    wo.stopAtEnd = false;
    const auto start = std::chrono::steady_clock::now();
    SimulationWorker worker(model, queue, wo, [&](const Model&, const State&, const StepStats&) {
      return std::chrono::steady_clock::now() - start < std::chrono::milliseconds(2500);
    });
    worker.start();
    Snapshot s;
    while (queue.pop(s)) {
    }
    worker.join();
    return worker.stepsByTeamSize();
  };
  const Spinners spinners(cores);
  ASSERT_EQ(spinners.started(), static_cast<std::size_t>(cores));
  const std::vector<std::uint64_t> fitted = stepsFor(true);
  ASSERT_EQ(fitted.size(), 3u);
  EXPECT_GT(fitted[1], 0u) << "the team kept 2 threads beside " << cores << " busy processes";
  const std::vector<std::uint64_t> fixed = stepsFor(false);
  ASSERT_EQ(fixed.size(), 3u);
  EXPECT_EQ(fixed[1], 0u);
  EXPECT_GT(fixed[2], 0u);
}

}  // namespace
}  // namespace propice
