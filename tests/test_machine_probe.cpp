// The machine probe's cache (round trip; a stale, damaged or missing file is probed again,
// never an error), the stepping plan following the probe's figures (fake ones, so that the
// choice is known), and the cost estimate against a hand computation. Nothing here is timed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "core/base/errors.hpp"
#include "core/physics/pmb_forces.hpp"
#include "core/run/cost_estimate.hpp"
#include "core/run/probe_cache.hpp"
#include "core/run/run_estimate.hpp"
#include "core/run/stepping_plan.hpp"
#include "core/scene/scene.hpp"
#include "probe_test_support.hpp"
#include "test_support.hpp"

using namespace propice;
using propice::test::fakeProbeFigures;

namespace {
ProbeCacheOptions cacheAt(const std::string& path, bool reprobe) {
  ProbeCacheOptions o;
  o.path = path;
  o.reprobe = reprobe;
  return o;
}

std::string tempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "propice_probe_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::filesystem::remove(path);
  return path;
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::trunc) << text;
}

ProbeKey floatCrushing() {
  ProbeKey k;
  k.horizonFactor = 3.015;
  k.crushes = true;
  k.precision = Precision::Float;
  return k;
}

// A size of the default milling scene's order: 5760 particles, 274 k bonds.
RunSize millingSize(bool stencilPossible) {
  RunSize s;
  s.particles = 5760;
  s.bonds = 274260;
  s.steps = 1000;
  s.dt = 1e-6;
  s.contactCandidates = 2000;
  s.stencilPossible = stencilPossible;
  return s;
}

}  // namespace

TEST(ProbeCache, RoundTripKeepsEveryFigureAndEveryKey) {
  const std::string path = tempPath("round_trip.json");
  ProbeFigures a = fakeProbeFigures(2e-9, 1e-9, 1e-5, 3e-5);
  a.key = floatCrushing();
  a.bonds = 1.7e5;
  a.largeBonds = 1.2e6;
  a.byThreads[1].largeStencilPerBond_s = 3e-9;
  a.byThreads[1].largeRowsPerBond_s = 4e-9;
  ProbeFigures b = fakeProbeFigures(1e-9, 3e-9, 1e-5, 3e-5);  // another key, same build
  ASSERT_TRUE(writeProbeCache(path, a));
  ASSERT_TRUE(writeProbeCache(path, b));
  const auto readA = readProbeCache(path, a.key, a.cpu, a.build);
  const auto readB = readProbeCache(path, b.key, b.cpu, b.build);
  ASSERT_TRUE(readA && readB);
  EXPECT_TRUE(readA->fromCache);
  ASSERT_EQ(readA->byThreads.size(), a.byThreads.size());
  for (std::size_t k = 0; k < a.byThreads.size(); ++k) {
    const ThreadCosts &x = a.byThreads[k], &y = readA->byThreads[k];
    EXPECT_EQ(x.threads, y.threads);
    EXPECT_EQ(x.stencilPerBond_s, y.stencilPerBond_s);
    EXPECT_EQ(x.rowsPerBond_s, y.rowsPerBond_s);
    EXPECT_EQ(x.largeStencilPerBond_s, y.largeStencilPerBond_s);
    EXPECT_EQ(x.largeRowsPerBond_s, y.largeRowsPerBond_s);
    EXPECT_EQ(x.perParticle_s, y.perParticle_s);
    EXPECT_EQ(x.perStep_s, y.perStep_s);
    EXPECT_EQ(x.perContactCandidate_s, y.perContactCandidate_s);
  }
  EXPECT_EQ(readA->bonds, 1.7e5);
  EXPECT_EQ(readA->largeBonds, 1.2e6);
  EXPECT_EQ(readB->byThreads[1].rowsPerBond_s, b.byThreads[1].rowsPerBond_s);
  // Writing a key again replaces its entry, the other stays.
  a.byThreads[0].rowsPerBond_s = 7e-9;
  ASSERT_TRUE(writeProbeCache(path, a));
  EXPECT_EQ(readProbeCache(path, a.key, a.cpu, a.build)->byThreads[0].rowsPerBond_s, 7e-9);
  EXPECT_TRUE(readProbeCache(path, b.key, b.cpu, b.build));
  const nlohmann::json file = nlohmann::json::parse(std::ifstream(path));
  EXPECT_EQ(file["entries"].size(), 2u);
}

TEST(ProbeCache, AnotherCpuOrBuildIsStale) {
  const std::string path = tempPath("stale.json");
  const ProbeFigures f = fakeProbeFigures(2e-9, 1e-9, 1e-5, 3e-5);
  ASSERT_TRUE(writeProbeCache(path, f));
  EXPECT_FALSE(readProbeCache(path, f.key, f.cpu, f.build + " (rebuilt)"));
  EXPECT_FALSE(readProbeCache(path, f.key, "another CPU", f.build));
  ProbeKey other = f.key;
  other.horizonFactor = 4;
  EXPECT_FALSE(readProbeCache(path, other, f.cpu, f.build));
  // A new build's figures replace the stale file's, not add to them.
  ProbeFigures rebuilt = f;
  rebuilt.build += " (rebuilt)";
  ASSERT_TRUE(writeProbeCache(path, rebuilt));
  EXPECT_FALSE(readProbeCache(path, f.key, f.cpu, f.build));
  EXPECT_TRUE(readProbeCache(path, f.key, f.cpu, rebuilt.build));
}

TEST(ProbeCache, MissingOrDamagedFileIsNoError) {
  const ProbeFigures f = fakeProbeFigures(2e-9, 1e-9, 1e-5, 3e-5);
  const std::string path = tempPath("damaged.json");
  EXPECT_FALSE(readProbeCache(path, f.key, f.cpu, f.build));  // missing
  for (const std::string& text :
       {std::string("not json at all"), std::string("{\"format\": 1, \"cpu\": "),
        std::string("[1, 2, 3]"), std::string("{\"format\": 1}")}) {
    writeText(path, text);
    EXPECT_FALSE(readProbeCache(path, f.key, f.cpu, f.build)) << text;
    ASSERT_TRUE(writeProbeCache(path, f)) << text;  // replaces the damaged file
    EXPECT_TRUE(readProbeCache(path, f.key, f.cpu, f.build)) << text;
  }
  // An entry with a figure that cannot be a cost is not used.
  nlohmann::json file = nlohmann::json::parse(std::ifstream(path));
  file["entries"][0]["by_threads"][0]["rows_per_bond_s"] = -1;
  writeText(path, file.dump());
  EXPECT_FALSE(readProbeCache(path, f.key, f.cpu, f.build));
  file["entries"][0]["by_threads"][0]["rows_per_bond_s"] = "fast";
  writeText(path, file.dump());
  EXPECT_FALSE(readProbeCache(path, f.key, f.cpu, f.build));
}

TEST(ProbeCache, DamagedCacheIsProbedAgainAndRewritten) {
  // The one test that runs the probe itself (a fraction of a second): its figures are whole,
  // and they replace what was in the file.
  const std::string path = tempPath("reprobe.json");
  writeText(path, "{ damaged");
  ProbeKey key;
  key.horizonFactor = 3.015;
  const ProbeFigures f = cachedProbe(key, cacheAt(path, false));
  EXPECT_FALSE(f.fromCache);
  ASSERT_FALSE(f.byThreads.empty());
  EXPECT_EQ(f.byThreads.front().threads, 1);
  for (const ThreadCosts& c : f.byThreads) {
    EXPECT_GT(c.rowsPerBond_s, 0);
    EXPECT_GT(c.stencilPerBond_s, 0);  // an elastic-brittle lattice block has a stencil
    EXPECT_GT(c.largeRowsPerBond_s, 0);
    EXPECT_GT(c.largeStencilPerBond_s, 0);
    EXPECT_GT(c.perStep_s, 0);
    EXPECT_TRUE(std::isfinite(c.perParticle_s) && c.perParticle_s >= 0);
    EXPECT_TRUE(std::isfinite(c.perContactCandidate_s) && c.perContactCandidate_s >= 0);
  }
  EXPECT_GT(f.largeBonds, f.bonds);
  EXPECT_GE(f.otherBusyCores, 0);  // Linux: /proc/stat
  const auto cached = readProbeCache(path, key, cpuModelName(), buildId());
  ASSERT_TRUE(cached);
  EXPECT_EQ(cached->otherBusyCores, f.otherBusyCores);
  EXPECT_EQ(cached->byThreads.front().rowsPerBond_s, f.byThreads.front().rowsPerBond_s);
  // Read back now, unless a re-probe is asked for.
  EXPECT_TRUE(cachedProbe(key, cacheAt(path, false)).fromCache);
  EXPECT_FALSE(cachedProbe(key, cacheAt(path, true)).fromCache);
}

TEST(ProbeCache, LoadDuringTheProbeIsKeptAndNamed) {
  const std::string path = tempPath("busy.json");
  std::filesystem::remove(path);
  ProbeFigures f = fakeProbeFigures(2e-9, 1e-9, 1e-5, 3e-5);
  f.otherBusyCores = 1.2;  // the other core of two was someone else's
  EXPECT_TRUE(probeTakenUnderLoad(f));
  ASSERT_TRUE(writeProbeCache(path, f));
  const auto cached = readProbeCache(path, f.key, f.cpu, f.build);
  ASSERT_TRUE(cached);
  EXPECT_DOUBLE_EQ(cached->otherBusyCores, 1.2);
  f.otherBusyCores = 0.05;
  EXPECT_FALSE(probeTakenUnderLoad(f));
  // Not known (no /proc/stat).
  f.otherBusyCores = -1;
  EXPECT_FALSE(probeTakenUnderLoad(f));
}

TEST(ProbeCache, LoadedProbeIsReplacedOnceTheMachineIsQuiet) {
  const std::string path = tempPath("requiet.json");
  std::filesystem::remove(path);
  ProbeFigures loaded = fakeProbeFigures(2e-9, 1e-9, 1e-5, 3e-5);
  loaded.otherBusyCores = 1.1;
  loaded.cpu = cpuModelName();  // what cachedProbe looks up
  loaded.build = buildId();
  ASSERT_TRUE(writeProbeCache(path, loaded));
  int probes = 0, loadChecks = 0;
  double loadNow = 1.0;
  ProbeCacheOptions options;
  options.path = path;
  options.loadNow = [&] {
    ++loadChecks;
    return loadNow;
  };
  options.probe = [&](const ProbeKey& key) {
    ++probes;
    ProbeFigures quiet = fakeProbeFigures(4e-9, 3e-9, 1e-5, 3e-5);
    quiet.key = key;
    quiet.cpu = cpuModelName();
    quiet.build = buildId();
    quiet.otherBusyCores = 0.02;
    return quiet;
  };
  // Still busy: the loaded figures are kept, not probed again.
  ProbeFigures got = cachedProbe(loaded.key, options);
  EXPECT_TRUE(got.fromCache);
  EXPECT_DOUBLE_EQ(got.otherBusyCores, 1.1);
  EXPECT_EQ(probes, 0);
  EXPECT_EQ(loadChecks, 1);
  // Load not known (no /proc/stat): kept as well.
  loadNow = -1;
  EXPECT_TRUE(cachedProbe(loaded.key, options).fromCache);
  EXPECT_EQ(probes, 0);
  // Quiet: probed again, and the new figures replace the loaded ones in the file.
  loadNow = 0.05;
  got = cachedProbe(loaded.key, options);
  EXPECT_FALSE(got.fromCache);
  EXPECT_EQ(probes, 1);
  EXPECT_DOUBLE_EQ(got.byThreads[0].stencilPerBond_s, 4e-9);
  const auto stored = readProbeCache(path, loaded.key, got.cpu, got.build);
  ASSERT_TRUE(stored);
  EXPECT_DOUBLE_EQ(stored->otherBusyCores, 0.02);
  // A quiet probe in the cache is used as it is: the load is not asked for.
  const int checks = loadChecks;
  EXPECT_TRUE(cachedProbe(loaded.key, options).fromCache);
  EXPECT_EQ(probes, 1);
  EXPECT_EQ(loadChecks, checks);
}

TEST(MachineProbe, LoadNowIsMeasuredWhereProcStatExists) {
  const double load = otherBusyCoresNow(0.05);
  if (!std::filesystem::exists("/proc/stat")) {
    EXPECT_LT(load, 0);
    return;
  }
  EXPECT_GE(load, 0.0);
  EXPECT_LE(load, std::thread::hardware_concurrency() + 1.0);  // jiffy rounding
}

TEST(CostEstimate, IsTheProbesCostsTimesTheCounts) {
  ProbeFigures f = fakeProbeFigures(2e-9, 1e-9, 1e-5, 3e-5);
  f.byThreads[0].perParticle_s = 4e-8;
  f.byThreads[0].perContactCandidate_s = 5e-8;
  const RunSize size = millingSize(true);
  // One thread, rows: 1e-5 + 5760 * 4e-8 + 274260 * 1e-9 + 2000 * 5e-8 s a step.
  const double rowsStep = 1e-5 + 5760 * 4e-8 + 274260 * 1e-9 + 2000 * 5e-8;
  const CostEstimate rows = estimateCost(f, size, false, 1, {}, 2);
  EXPECT_DOUBLE_EQ(rows.step_s, rowsStep);
  EXPECT_DOUBLE_EQ(rows.stepping_s, 1000 * rowsStep);
  EXPECT_DOUBLE_EQ(rows.expectedWallTime, 1000 * rowsStep);
  EXPECT_DOUBLE_EQ(rows.bondUpdates, 274260.0 * 1000);
  EXPECT_DOUBLE_EQ(rows.assumedRate, 274260.0 / rowsStep);
  EXPECT_FALSE(rows.stencil);
  // The stencil's per-bond figure where it is walked; the rows' where it cannot be.
  const double stencilStep = rowsStep + 274260 * (2e-9 - 1e-9);
  EXPECT_DOUBLE_EQ(estimateCost(f, size, true, 1, {}, 2).step_s, stencilStep);
  EXPECT_DOUBLE_EQ(estimateCost(f, millingSize(false), true, 1, {}, 2).step_s, rowsStep);
  // Frames on a free core overlap the stepping: the longer of the two.
  const OutputLoad frames{150, 0.05};
  EXPECT_DOUBLE_EQ(estimateCost(f, size, false, 1, frames, 2).expectedWallTime,
                   std::max(1000 * rowsStep, 7.5));
  EXPECT_DOUBLE_EQ(estimateCost(f, size, false, 1, {150, 1.0}, 2).expectedWallTime, 150.0);
  // On every core they add up; and a count above those probed costs as the most probed.
  const CostEstimate two = estimateCost(f, size, false, 2, frames, 2);
  const double twoStep = 3e-5 + 274260 * 1e-9 / 2;  // the fake's 2-thread figures
  EXPECT_DOUBLE_EQ(two.step_s, twoStep);
  EXPECT_DOUBLE_EQ(two.output_s, 7.5);
  EXPECT_DOUBLE_EQ(two.expectedWallTime, 1000 * twoStep + 7.5);
  EXPECT_DOUBLE_EQ(estimateCost(f, size, false, 8, frames, 16).step_s, twoStep);
}

TEST(CostEstimate, PerBondCostGrowsWithTheModelBetweenTheTwoBlocks) {
  ProbeFigures f = fakeProbeFigures(1e-9, 3e-9, 1e-5, 3e-5);
  f.bonds = 1e5;
  f.largeBonds = 1e6;
  ThreadCosts& one = f.byThreads[0];
  one.largeStencilPerBond_s = 2e-9;
  one.largeRowsPerBond_s = 5e-9;
  EXPECT_DOUBLE_EQ(perBondAt(f, one, true, 1e4), 1e-9);  // below the small block: its figure
  EXPECT_DOUBLE_EQ(perBondAt(f, one, true, std::sqrt(1e5 * 1e6)), 1.5e-9);  // halfway in log
  EXPECT_DOUBLE_EQ(perBondAt(f, one, true, 1e7), 2e-9);  // above the large block: its figure
  EXPECT_DOUBLE_EQ(perBondAt(f, one, false, std::sqrt(1e5 * 1e6)), 4e-9);
  // The estimate takes it: 1e7 bonds on 1 thread, stencil.
  RunSize size;
  size.bonds = 1e7;
  size.steps = 10;
  size.stencilPossible = true;
  EXPECT_DOUBLE_EQ(estimateCost(f, size, true, 1, {}, 2).step_s, 1e-5 + 1e7 * 2e-9);
  // Without a large block's figures the small block's hold at any size.
  one.largeStencilPerBond_s = 0;
  EXPECT_DOUBLE_EQ(perBondAt(f, one, true, 1e7), 1e-9);
}

TEST(SteppingPlan, TakesTheLayoutTheProbeFoundFaster) {
  const RunSize size = millingSize(true);
  // Stencil 2x faster per bond than the rows (as on the AVX-512 machine).
  const SteppingPlan stencil =
      planStepping(fakeProbeFigures(1e-9, 2e-9, 1e-5, 3e-5), size, 0, {}, std::nullopt, 2);
  EXPECT_EQ(stencil.layout, BondLayout::Best);
  EXPECT_TRUE(stencil.stencil);
  EXPECT_NE(stencil.why.find("lattice stencil: 2e+09 bond updates/s against 1e+09"),
            std::string::npos)
      << stencil.why;
  // Rows faster (as on the AVX2 machine: 56.6 against 72.1 ms a kernel call).
  const SteppingPlan rows =
      planStepping(fakeProbeFigures(2e-9, 1.6e-9, 1e-5, 3e-5), size, 0, {}, std::nullopt, 2);
  EXPECT_EQ(rows.layout, BondLayout::Rows);
  EXPECT_FALSE(rows.stencil);
  EXPECT_NE(rows.why.find("partner-list rows"), std::string::npos) << rows.why;
  // No stencil possible (bonds that are no lattice stencil): Best, which walks the rows.
  const SteppingPlan only =
      planStepping(fakeProbeFigures(1e-9, 2e-9, 1e-5, 3e-5), millingSize(false), 0);
  EXPECT_EQ(only.layout, BondLayout::Best);
  EXPECT_FALSE(only.stencil);
  // A layout fixed by a checkpoint stays, whatever the probe says.
  const SteppingPlan fixed =
      planStepping(fakeProbeFigures(1e-9, 2e-9, 1e-5, 3e-5), size, 0, {}, BondLayout::Rows, 2);
  EXPECT_EQ(fixed.layout, BondLayout::Rows);
  EXPECT_FALSE(fixed.stencil);
}

// A layout the user fixes (`propice --layout`, PROPICE_LAYOUT) is the run's whatever the probe
// found faster: the two layouts sum the bonds in different orders, and a run whose probe was
// replaced in between could otherwise take the other one and other bits.
TEST(SteppingPlan, ALayoutTheUserFixesIsTheRunsWhateverTheProbeSays) {
  const Scene scene = parseScene(test::miniMillingScene(""),
                                 std::string(PROPICE_SOURCE_DIR) + "/tests/inline.toml");
  const ProbeFigures stencilFaster = fakeProbeFigures(1e-9, 2e-9, 1e-5, 3e-5);
  const ProbeFigures rowsFaster = fakeProbeFigures(2e-9, 1.6e-9, 1e-5, 3e-5);
  const char* before = std::getenv(kLayoutEnvironmentVariable);
  const std::string keep = before ? before : "";
  unsetenv(kLayoutEnvironmentVariable);
  EXPECT_EQ(estimateRun(scene, 2, &stencilFaster).layout, BondLayout::Best);
  EXPECT_EQ(estimateRun(scene, 2, &rowsFaster).layout, BondLayout::Rows);
  setenv(kLayoutEnvironmentVariable, "rows", 1);
  EXPECT_EQ(estimateRun(scene, 2, &stencilFaster).layout, BondLayout::Rows);
  setenv(kLayoutEnvironmentVariable, "stencil", 1);
  EXPECT_EQ(estimateRun(scene, 2, &rowsFaster).layout, BondLayout::Best);
  setenv(kLayoutEnvironmentVariable, "best", 1);
  EXPECT_EQ(estimateRun(scene, 2, &rowsFaster).layout, BondLayout::Rows);
  setenv(kLayoutEnvironmentVariable, "diagonal", 1);
  try {
    (void)estimateRun(scene, 2, &rowsFaster);
    ADD_FAILURE() << "an unknown layout was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("PROPICE_LAYOUT"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("best, stencil, rows"), std::string::npos) << e.what();
  }
  if (before) {
    setenv(kLayoutEnvironmentVariable, keep.c_str(), 1);
  } else {
    unsetenv(kLayoutEnvironmentVariable);
  }
}

TEST(SteppingPlan, TakesTheFasterThreadCount) {
  // The fake's 2 threads halve the per-bond cost but add 3e-5 s a step against 1e-5.
  const ProbeFigures f = fakeProbeFigures(1e-9, 2e-9, 1e-5, 3e-5);
  RunSize tiny = millingSize(true);
  tiny.particles = 500;
  tiny.bonds = 10000;  // 1 thread: 2e-5 s a step; 2 threads: 3.5e-5 s
  tiny.contactCandidates = 0;
  EXPECT_EQ(planStepping(f, tiny, 0, {}, std::nullopt, 2).threads, 1);
  EXPECT_EQ(planStepping(f, millingSize(true), 0, {}, std::nullopt, 2).threads, 2);
  // Asked for: kept.
  EXPECT_EQ(planStepping(f, tiny, 2, {}, std::nullopt, 2).threads, 2);
  // Frames that take a core: one thread leaves it to them (the milling size steps in
  // 0.284 ms on 1 thread, 0.167 ms on 2; 150 frames of 1 ms overlap on 1 thread only).
  const SteppingPlan withFrames =
      planStepping(f, millingSize(true), 0, OutputLoad{150, 1.0}, std::nullopt, 2);
  EXPECT_EQ(withFrames.threads, 1);
  EXPECT_DOUBLE_EQ(withFrames.cost.expectedWallTime, 150.0);
}

TEST(CostEstimate, TimedStepOfTheModelIsTheStepInItsLayout) {
  const ProbeFigures f = fakeProbeFigures(1e-9, 2e-9, 1e-5, 3e-5);
  RunSize size = millingSize(true);
  const double probedStep = estimateCost(f, size, true, 2, {}, 2).step_s;
  size.timedStencil = true;
  size.timedStep_s = {{1, 4e-4}, {2, 3e-4}};
  const CostEstimate timed = estimateCost(f, size, true, 2, {}, 2);
  EXPECT_TRUE(timed.stepTimedOnModel);
  EXPECT_DOUBLE_EQ(timed.step_s, 3e-4);
  EXPECT_DOUBLE_EQ(timed.stepping_s, 1000 * 3e-4);
  EXPECT_DOUBLE_EQ(estimateCost(f, size, true, 1, {}, 2).step_s, 4e-4);
  // The other layout was not timed: the probe's figures compose it.
  EXPECT_FALSE(estimateCost(f, size, false, 2, {}, 2).stepTimedOnModel);
  // A thread count not timed neither.
  size.timedStep_s = {{1, 4e-4}};
  EXPECT_DOUBLE_EQ(estimateCost(f, size, true, 2, {}, 2).step_s, probedStep);
  // The plan compares the timed steps and says so.
  size.timedStep_s = {{1, 2e-4}, {2, 3e-4}};
  const SteppingPlan plan = planStepping(f, size, 0, {}, BondLayout::Best, 2);
  EXPECT_EQ(plan.threads, 1);
  EXPECT_NE(plan.why.find("timed on this scene at its start and in the middle of its run"),
            std::string::npos)
      << plan.why;
  EXPECT_EQ(plan.why.find("cores busy"), std::string::npos) << plan.why;
  // A step timed while other processes shared the cores is not used, and the plan says so.
  size.timedOtherBusyCores = 1.1;
  EXPECT_FALSE(estimateCost(f, size, true, 2, {}, 2).stepTimedOnModel);
  EXPECT_DOUBLE_EQ(estimateCost(f, size, true, 2, {}, 2).step_s, probedStep);
  const SteppingPlan loaded = planStepping(f, size, 0, {}, BondLayout::Best, 2);
  EXPECT_NE(loaded.why.find("the step timed on this scene is not used: other "
                            "processes kept 1.1 cores busy"),
            std::string::npos)
      << loaded.why;
  size.timedOtherBusyCores = 0.1;  // below kBusyProbeCores: a quiet machine
  EXPECT_TRUE(estimateCost(f, size, true, 2, {}, 2).stepTimedOnModel);
  EXPECT_EQ(planStepping(f, size, 0, {}, BondLayout::Best, 2).why.find("cores busy"),
            std::string::npos);
}

TEST(MachineProbe, PerBondCostSurvivesASmallBlockSlowedByLoad) {
  // The difference of the two blocks' calls, per bond of the difference.
  EXPECT_DOUBLE_EQ(perBondFromBlocks(1e-3, 1e-4, 1e6, 1e4), 9e-4 / 990000);
  // The small block slowed beyond the large one: not free bonds but the large block's call.
  EXPECT_DOUBLE_EQ(perBondFromBlocks(1e-3, 1.2e-3, 1e6, 1e4), 1e-3 / 1e6);
  // A difference under half the large call is noise as well.
  EXPECT_DOUBLE_EQ(perBondFromBlocks(1e-3, 6e-4, 1e6, 1e4), 1e-3 / 1e6);
}

TEST(MachineProbe, TimesTheModelsOwnStepAtEachThreadCount) {
  const auto model = test::modelFromToml(test::miniMillingScene(""));
  const bool tasksListed = std::filesystem::exists("/proc/self/task");
  const auto threadsNow = [&]() -> std::ptrdiff_t {
    if (!tasksListed) return 0;
    return std::distance(std::filesystem::directory_iterator("/proc/self/task"),
                         std::filesystem::directory_iterator());
  };
  const std::ptrdiff_t before = threadsNow();
  double otherBusyCores = -2;
  const auto times = timeModelSteps(*model, {1, 2}, &otherBusyCores);
  ASSERT_EQ(times.size(), 2u);
  // The load beside the timing is measured where /proc/stat exists, else -1.
  if (std::filesystem::exists("/proc/stat")) {
    EXPECT_GE(otherBusyCores, 0);
  } else {
    EXPECT_EQ(otherBusyCores, -1);
  }
  EXPECT_EQ(times[0].first, 1);
  EXPECT_EQ(times[1].first, 2);
  for (const auto& [threads, step_s] : times) {
    EXPECT_GT(step_s, 0) << threads;
    EXPECT_LT(step_s, 1.0) << threads;  // a step of a few hundred particles
  }
  // The timing's team is given back, as the probe's (core/base/thread_team.hpp).
  EXPECT_LE(threadsNow(), before);
  // And the size of a built model carries them, in its layout.
  const RunSize size = timedRunSizeOf(*model, fakeProbeFigures(1e-9, 2e-9, 1e-5, 3e-5), 0);
  EXPECT_EQ(size.timedStencil, usesLatticeStencil(*model));
  EXPECT_EQ(size.timedStep_s.size(), 2u);
}

TEST(MachineProbe, StateCarriedToATimeHasTheIceFedAndTheClockThere) {
  // The timed step's second half: the ice carried by its feed to the middle of the run, so
  // that the propeller, posed by the clock, stands in it.
  const auto model = test::modelFromToml(test::miniMillingScene(""));
  const State start = makeInitialState(*model);
  const double t = 0.5 * model->time.dt * static_cast<double>(model->time.steps);
  const State carried = stateCarriedTo(*model, t);
  EXPECT_DOUBLE_EQ(carried.time, t);
  EXPECT_EQ(carried.step, static_cast<std::uint64_t>(std::llround(t / model->time.dt)));
  ASSERT_EQ(carried.position.size(), start.position.size());
  const Vec3 drift = Vec3(-0.5, 0, 0) * t;
  for (std::size_t i = 0; i < start.position.size(); ++i) {
    EXPECT_LT((carried.position[i] - start.position[i] - drift).norm(), 1e-12) << i;
  }
  EXPECT_EQ(carried.velocity, start.velocity);
}

TEST(SteppingPlan, LiveViewLeavesItsCoreToTheRenderer) {
  const ProbeFigures f = fakeProbeFigures(1e-9, 2e-9, 1e-5, 3e-5);
  RunSize size = millingSize(true);
  // The default scene's steps as timed on 2026-12-18: 0.35 ms on 1 thread, 0.26 on 2.
  size.timedStencil = true;
  size.timedStep_s = {{1, 3.5e-4}, {2, 2.6e-4}};
  OutputLoad live;
  live.frontEndCores = 0.6;
  // On 2 cores a team of 2 shares a core with the view: 0.26 / 0.4 = 0.65 ms a step.
  EXPECT_DOUBLE_EQ(estimateCost(f, size, true, 2, live, 2).step_s, 2.6e-4 / 0.4);
  EXPECT_DOUBLE_EQ(estimateCost(f, size, true, 1, live, 2).step_s, 3.5e-4);
  EXPECT_EQ(planStepping(f, size, 0, live, BondLayout::Best, 2).threads, 1);
  EXPECT_EQ(planStepping(f, size, 0, {}, BondLayout::Best, 2).threads, 2);
  // On 8 cores the count the view leaves (7) is a candidate beside those probed.
  const std::vector<int> counts = candidateThreadCounts(f, 0, live, 8);
  EXPECT_NE(std::find(counts.begin(), counts.end(), 7), counts.end());
  EXPECT_EQ(candidateThreadCounts(f, 3, live, 8), std::vector<int>{3});  // asked for: kept
}
