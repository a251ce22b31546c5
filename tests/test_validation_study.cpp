// Study object: variant expansion, short keys, error against the finest variant, Pareto front,
// histories pooled into ensemble means with standard errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/analysis/load_table.hpp"
#include "core/analysis/study.hpp"
#include "core/base/errors.hpp"
#include "test_support.hpp"

using namespace propice;
namespace fs = std::filesystem;

TEST(Study, AxesExpandToTheCartesianProductLastAxisFastest) {
  const std::vector<StudyAxis> axes = {parseStudyAxis("dx=4e-3,3e-3"), parseStudyAxis("m=2,3,4")};
  EXPECT_EQ(axes[0].key, "ice.dx");
  EXPECT_EQ(axes[1].key, "ice.horizon_factor");
  EXPECT_EQ(parseStudyAxis("precision=float,double").key, "precision");
  EXPECT_EQ(parseStudyAxis("body.0.contact=continuous").key, "body.0.contact");
  // A vector key: the commas inside [...] do not split the list.
  const StudyAxis depth = parseStudyAxis("ice.center=[0.05,0,0.16],[0.05,0,0.15]");
  ASSERT_EQ(depth.values.size(), 2u);
  EXPECT_EQ(depth.values[1], "[0.05,0,0.15]");
  const auto variants = expandVariants(axes);
  ASSERT_EQ(variants.size(), 6u);
  EXPECT_EQ(variants[0].label(), "dx=4e-3 m=2");
  EXPECT_EQ(variants[1].label(), "dx=4e-3 m=3");
  EXPECT_EQ(variants[5].label(), "dx=3e-3 m=4");
  EXPECT_EQ(variants[5].overrides(),
            (std::vector<std::string>{"ice.dx=3e-3", "ice.horizon_factor=4"}));
  EXPECT_DOUBLE_EQ(*variants[2].number("ice.horizon_factor"), 4.0);
  EXPECT_FALSE(variants[2].number("time.dt").has_value());
  EXPECT_EQ(expandVariants({}).size(), 1u);
  EXPECT_THROW(parseStudyAxis("dx"), InputError);
  EXPECT_THROW(parseStudyAxis("dx=1,,2"), InputError);
}

// A tied axis sets several keys in each of its variants (the "all simplifications together"
// point of docs/model-no-more.md), and a value with the wrong number of parts is refused.
TEST(Study, TiedAxisSetsItsKeysTogether) {
  const StudyAxis tied = parseStudyAxis("ice.extent+ice.active_region=block+false,auto+true");
  EXPECT_EQ(tied.key, "ice.extent+ice.active_region");
  const auto variants = expandVariants({tied, parseStudyAxis("precision=double,float")});
  ASSERT_EQ(variants.size(), 4u);
  EXPECT_EQ(
      variants[3].overrides(),
      (std::vector<std::string>{"ice.extent=auto", "ice.active_region=true", "precision=float"}));
  EXPECT_EQ(variants[3].axisValues, (std::vector<std::string>{"auto+true", "float"}));
  EXPECT_THROW(parseStudyAxis("ice.extent+ice.active_region=auto"), InputError);
  EXPECT_THROW(parseStudyAxis("ice.extent+=auto+true"), InputError);
}

TEST(Study, ParetoFrontOnAHandMadeSet) {
  // (cost, error): C is dominated by B; E ties B's cost with a larger error; D is the
  // most expensive but the most accurate; A the cheapest.
  const std::vector<double> cost = {1, 2, 3, 10, 2};
  const std::vector<double> error = {0.5, 0.2, 0.3, 0.01, 0.25};
  const std::vector<bool> front = paretoFront(cost, error);
  EXPECT_EQ(front, (std::vector<bool>{true, true, false, true, false}));
  // Identical points do not dominate each other.
  EXPECT_EQ(paretoFront({1, 1}, {0.1, 0.1}), (std::vector<bool>{true, true}));
}

namespace {
VariantResult made(double dx, double m, double wall, std::vector<double> metrics) {
  VariantResult r;
  r.dx_m = dx;
  r.horizonFactor = m;
  r.wall_s = wall;
  r.bondUpdates = wall * 1e8;
  r.metrics = std::move(metrics);
  return r;
}
}  // namespace

TEST(Study, ErrorsAgainstTheFinestVariant) {
  std::vector<VariantResult> rs = {made(4e-3, 3, 1, {110, -50}), made(2e-3, 2, 5, {104, -48}),
                                   made(2e-3, 4, 9, {100, -40}), made(3e-3, 4, 3, {90, -41})};
  rs.push_back(made(1e-3, 4, 50, {0, 0}));
  rs.back().failure = "did not run";  // never the reference
  EXPECT_EQ(finestVariant(rs), 2u);   // smallest dx, then the largest m
  const std::vector<std::string> names = {"Mx", "Fx"};
  const std::string ref = evaluateStudy(rs, names);
  EXPECT_NE(ref.find("finest"), std::string::npos);
  EXPECT_TRUE(rs[2].reference);
  EXPECT_DOUBLE_EQ(rs[2].error, 0.0);
  EXPECT_NEAR(rs[0].errors[0], 0.10, 1e-12);
  EXPECT_NEAR(rs[0].errors[1], 0.25, 1e-12);
  EXPECT_NEAR(rs[0].error, 0.25, 1e-12);  // the largest metric error
  EXPECT_NEAR(rs[1].error, 0.20, 1e-12);
  EXPECT_NEAR(rs[3].error, 0.10, 1e-12);
  // Pareto in (wall, error): 0 (1 s, 0.25), 3 (3 s, 0.10), 2 (9 s, 0); 1 (5 s, 0.2) is
  // dominated by 3.
  EXPECT_TRUE(rs[0].pareto);
  EXPECT_FALSE(rs[1].pareto);
  EXPECT_TRUE(rs[2].pareto);
  EXPECT_TRUE(rs[3].pareto);
  EXPECT_FALSE(rs[4].pareto);
  EXPECT_TRUE(rs[4].errors.empty());

  // An analytical reference replaces the finest variant; no variant is then "the reference".
  evaluateStudy(rs, names, {100.0, -40.0});
  EXPECT_FALSE(rs[2].reference);
  EXPECT_NEAR(rs[0].error, 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(relativeError(0.1, 0.0), 0.1);
}

TEST(Study, HistoriesPoolToMeanSpreadAndStandardErrors) {
  VariantResult a = made(2e-3, 3, 10, {});
  a.historyMetrics = {{1.0, -10}, {3.0, -14}};
  poolHistories(a);
  EXPECT_DOUBLE_EQ(a.metrics[0], 2.0);
  EXPECT_DOUBLE_EQ(a.metrics[1], -12.0);
  EXPECT_DOUBLE_EQ(a.spreads[0], std::sqrt(2.0));  // n - 1 in the denominator
  EXPECT_DOUBLE_EQ(a.spreads[1], std::sqrt(8.0));
  VariantResult b = made(4e-3, 3, 1, {});
  b.historyMetrics = {{2.5, -12}, {2.5, -12}, {2.5, -12}, {2.5, -12}};
  poolHistories(b);
  EXPECT_DOUBLE_EQ(b.spreads[0], 0.0);
  std::vector<VariantResult> rs = {a, b};
  evaluateStudy(rs, {"Mx", "Fx"});
  ASSERT_TRUE(rs[0].reference);  // the finer one
  EXPECT_EQ(rs[0].errorSes, (std::vector<double>{0.0, 0.0}));
  EXPECT_NEAR(rs[1].errors[0], 0.25, 1e-12);
  // b's own spread is 0: the standard error is the reference mean's, sd / sqrt(2) / |mean|.
  EXPECT_NEAR(rs[1].errorSes[0], 1.0 / 2.0, 1e-12);
  EXPECT_NEAR(rs[1].errorSes[1], 2.0 / 12.0, 1e-12);
  // 8 % spread, 2 % at two standard errors of a difference: 8 (0.08 / 0.02)^2 = 128.
  EXPECT_EQ(historiesToResolve(0.08, 1.0, 0.02), 128);
  EXPECT_EQ(historiesToResolve(0.0, 1.0, 0.02), 1);
}

// End to end on a small milling scene: each history is a run of its own with the modulus
// perturbed, so the histories differ, and the study pools them.
namespace {
// The small milling scene as a file in `dir` (created), its propeller file found in the source
// tree.
fs::path writeMiniScene(const fs::path& dir) {
  std::string toml = test::miniMillingScene("");
  const std::string rel = "../assets/";
  toml.replace(toml.find(rel), rel.size(), std::string(PROPICE_SOURCE_DIR) + "/assets/");
  fs::create_directories(dir);
  const fs::path scene = dir / "mini.toml";
  std::ofstream(scene) << "name = \"mini\"\n" << toml;
  return scene;
}
}  // namespace

TEST(Study, EachHistoryIsAnotherRunOfTheSameVariant) {
  const fs::path dir = fs::temp_directory_path() / "propice_study_histories_test";
  const fs::path scene = writeMiniScene(dir);
  Study study(scene.string(), {"time.duration=6e-4"}, {}, 3);
  study.keepLoadsIn((dir / "loads").string());
  std::size_t calls = 0;
  study.run([&](std::size_t, std::size_t n, const VariantResult& r) {
    EXPECT_EQ(n, 3u);
    EXPECT_TRUE(r.failure.empty()) << r.failure;
    ++calls;
  });
  EXPECT_EQ(calls, 3u);
  ASSERT_EQ(study.results().size(), 1u);
  const VariantResult& r = study.results()[0];
  ASSERT_EQ(r.historyMetrics.size(), 3u);
  EXPECT_NE(r.historyMetrics[0][2], r.historyMetrics[1][2]);  // mean thrust differs
  double mean = 0;
  for (const auto& h : r.historyMetrics) mean += h[2] / 3;
  EXPECT_NEAR(r.metrics[2], mean, 1e-12 * std::abs(mean));
  EXPECT_GT(r.spreads[2], 0.0);
  study.writeHistoriesCsv((dir / "histories.csv").string());
  std::ifstream in(dir / "histories.csv");
  std::string line;
  std::size_t rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 4u);  // header and three histories
  for (int h = 0; h < 3; ++h) {
    EXPECT_TRUE(fs::exists(dir / "loads" / ("v0_h" + std::to_string(h) + ".csv"))) << h;
  }
  fs::remove_all(dir);
}

// --from: the metrics of the later part of each run only, and a time the scene's run never
// reaches refused by name.
TEST(Study, MetricsFromATimeAreThoseOfTheLaterPart) {
  const fs::path dir = fs::temp_directory_path() / "propice_study_from_test";
  const fs::path scene = writeMiniScene(dir);
  Study whole(scene.string(), {"time.duration=6e-4"}, {}, 1);
  Study later(scene.string(), {"time.duration=6e-4"}, {}, 1);
  for (double bad : {-1e-4, 6e-4, 1.0}) {
    try {
      later.measureFrom(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--from"), std::string::npos) << e.what();
    }
  }
  later.measureFrom(3e-4);
  later.keepLoadsIn((dir / "loads").string());
  whole.run();
  later.run();
  ASSERT_TRUE(later.results()[0].failure.empty()) << later.results()[0].failure;
  // The later half's mean thrust from the run's own load history (loads.csv format).
  const LoadTable table = readLoadTable((dir / "loads" / "v0_h0.csv").string());
  const std::size_t time = table.column("time_s"), fx = table.column("Fx_N");
  double sum = 0;
  int n = 0;
  for (const auto& row : table.rows) {
    if (row[time] < 3e-4) continue;
    sum += row[fx];
    ++n;
  }
  ASSERT_GT(n, 0);
  EXPECT_NEAR(later.results()[0].metrics[2], sum / n, 1e-6 * std::abs(sum / n) + 1e-9);
  EXPECT_NE(later.results()[0].metrics[2], whole.results()[0].metrics[2]);
  fs::remove_all(dir);
}

// The time left after some runs: the remaining estimates scaled as the runs made came out.
TEST(Study, RemainingTimeScalesTheEstimatesAsTheRunsSoFarCameOut) {
  const std::vector<double> estimated = {10, 20, 30, 40};
  EXPECT_DOUBLE_EQ(remainingStudyTime(estimated, 0, 0), 100);  // nothing run: as estimated
  EXPECT_DOUBLE_EQ(remainingStudyTime(estimated, 1, 15), 1.5 * 90);
  EXPECT_DOUBLE_EQ(remainingStudyTime(estimated, 2, 15), 0.5 * 70);
  EXPECT_DOUBLE_EQ(remainingStudyTime(estimated, 4, 120), 0);
  // Runs without an estimate (failed, or none could be made) scale nothing.
  EXPECT_DOUBLE_EQ(remainingStudyTime({0, 20}, 1, 0), 20);
}
