// Team threads given back: parallel work done away from the stepping thread leaves no OpenMP
// team behind (core/base/thread_team.hpp says why that matters).
#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <thread>

#include "core/base/thread_team.hpp"
#include "test_support.hpp"

namespace propice {
namespace {

std::size_t processThreads() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& task : std::filesystem::directory_iterator("/proc/self/task"))
    ++n;
  return n;
}

// On a thread of its own, so that the test binary's other teams do not count.
template <class F>
void onFreshThread(F&& f) {
  std::thread t(std::forward<F>(f));
  t.join();
}

TEST(ThreadTeam, ReleasedTeamThreadsEnd) {
  if (!std::filesystem::exists("/proc/self/task")) GTEST_SKIP() << "no /proc/self/task here";
  onFreshThread([] {
    const std::size_t before = processThreads();
    int inTeam = 0;
#pragma omp parallel num_threads(2) reduction(+ : inTeam)
    inTeam += 1;
    ASSERT_EQ(inTeam, 2);
    EXPECT_EQ(processThreads(), before + 1) << "libgomp keeps the team's second thread";
    releaseThisThreadsTeam();
    EXPECT_EQ(processThreads(), before);
    // A later region starts a new team.
    inTeam = 0;
#pragma omp parallel num_threads(2) reduction(+ : inTeam)
    inTeam += 1;
    EXPECT_EQ(inTeam, 2);
    releaseThisThreadsTeam();
  });
}

TEST(ThreadTeam, InitialStateLeavesNoTeamBehind) {
  if (!std::filesystem::exists("/proc/self/task")) GTEST_SKIP() << "no /proc/self/task here";
  const auto model = test::modelFromToml(test::miniMillingScene(""));
  onFreshThread([&] {
    omp_set_num_threads(2);
    const std::size_t before = processThreads();
    const State s = makeInitialState(*model);
    EXPECT_EQ(processThreads(), before);
    EXPECT_EQ(s.position.size(), model->particleCount());
  });
}

}  // namespace
}  // namespace propice
