// Checkpoints: a run resumed from one continues bit for bit (loads, positions, damage) at a
// moment inside a fracture history and during a contact; a damaged, truncated or foreign
// checkpoint is refused with a message, never half-read.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/base/errors.hpp"
#include "core/run/checkpoint.hpp"
#include "test_support.hpp"

using namespace propice;

namespace {

std::string tempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "propice_checkpoint_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Bit equality of two load histories (every number of every row).
void expectSameLoads(const std::vector<LoadSample>& a, const std::vector<LoadSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(std::memcmp(&a[k].time_s, &b[k].time_s, sizeof(double)), 0) << "row " << k;
    ASSERT_EQ(a[k].bodies.size(), b[k].bodies.size());
    for (std::size_t j = 0; j < a[k].bodies.size(); ++j) {
      const BodyLoad &x = a[k].bodies[j], &y = b[k].bodies[j];
      ASSERT_EQ(x.perGroup.size(), y.perGroup.size());
      EXPECT_EQ(x.total.force, y.total.force) << "row " << k;
      EXPECT_EQ(x.total.moment, y.total.moment) << "row " << k;
      for (std::size_t g = 0; g < x.perGroup.size(); ++g) {
        EXPECT_EQ(x.perGroup[g].force, y.perGroup[g].force) << "row " << k << " group " << g;
      }
    }
  }
}

// Runs `toml` to its end twice: straight through, and stopped at the first step at which a
// blade is in contact while bonds are breaking, checkpointed, read back and continued.
void expectResumeIsBitIdentical(const std::string& toml, const std::string& name,
                                BondLayout layout = BondLayout::Best) {
  const auto model = test::modelFromToml(toml, {}, layout);
  State straight = makeInitialState(*model);
  State stopped = makeInitialState(*model);
  std::uint64_t stopAt = 0;
  while (static_cast<long>(straight.step) < model->time.steps) {
    const std::size_t broken = straight.brokenBonds;
    const StepStats stats = step(*model, straight);
    if (stopAt == 0 && broken > 0 && straight.brokenBonds > broken && stats.contact.events > 0) {
      stopAt = straight.step;
    }
  }
  ASSERT_GT(stopAt, 0u) << "no step with contact and breaking bonds";
  ASSERT_LT(stopAt, straight.step);
  while (stopped.step < stopAt) step(*model, stopped);
  const std::string path = tempPath(name);
  writeCheckpoint(path, *model, stopped, {});
  Checkpoint resumed = readCheckpoint(path);
  EXPECT_EQ(resumed.state.step, stopAt);
  EXPECT_EQ(resumed.model->bondLayout, layout);  // the walk the run started with
  EXPECT_EQ(resumed.run.layout, layout);
  while (static_cast<long>(resumed.state.step) < model->time.steps) {
    step(*resumed.model, resumed.state);
  }
  expectSameLoads(straight.loads.history(), resumed.state.loads.history());
  EXPECT_EQ(straight.position, resumed.state.position);
  EXPECT_EQ(straight.broken, resumed.state.broken);
  EXPECT_EQ(straight.plasticSet, resumed.state.plasticSet);
  EXPECT_EQ(straight.ledger.fracture, resumed.state.ledger.fracture);
  EXPECT_EQ(straight.contactImpulseOnIce, resumed.state.contactImpulseOnIce);
  EXPECT_EQ(straight.ledger.panelCrushing, resumed.state.ledger.panelCrushing);
  EXPECT_EQ(straight.crushedThrough, resumed.state.crushedThrough);
  EXPECT_GT(straight.brokenBonds, 0u);
}

std::vector<char> fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void writeBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), bytes.size());
}
std::string refusal(const std::string& path) {
  try {
    readCheckpoint(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Checkpoint, ResumeInsideFractureAndContactIsBitIdentical) {
  expectResumeIsBitIdentical(test::miniMillingScene(""), "elastic_brittle");
}

TEST(Checkpoint, ResumeKeepsTheRowsTheProbeChose) {
  // The machine probe may choose the rows where the stencil is possible; the resumed run
  // walks them too, or its forces would be summed in another order.
  expectResumeIsBitIdentical(test::miniMillingScene(""), "rows", BondLayout::Rows);
}

TEST(Checkpoint, ResumeOfCrushingIceInFloatIsBitIdentical) {
  // Rows with plastic sets and the granular medium, in single precision.
  expectResumeIsBitIdentical(
      "precision = \"float\"\n" + test::miniMillingScene("compressive_strength = 5e6\n"
                                                         "crushed_damping_ratio = 0.5\n"
                                                         "crushed_friction = 0.3",
                                                         "friction = 0.1"),
      "crushing");
}

TEST(Checkpoint, ResumeWhileBladesCrushAtThePanelsIsBitIdentical) {
  // The particles' entry points on the blades are state: a resume that lost them would treat
  // the particles inside a blade as new entries, or as free.
  const std::string toml =
      test::miniMillingScene("compressive_strength = 5e6", "crushing_pressure = 5e6");
  expectResumeIsBitIdentical(toml, "panel_crushing");
  const auto model = test::modelFromToml(toml);
  State state = makeInitialState(*model);
  while (static_cast<long>(state.step) < model->time.steps) step(*model, state);
  EXPECT_GT(state.ledger.panelCrushing, 0) << "the blades crushed nothing";
}

TEST(Checkpoint, ResumeAtTwoThreadsIsBitIdentical) {
  // Both runs at two OpenMP threads: the force loops split the particles in fixed static
  // blocks, and a reduction of two partial sums into 0 gives the same bits in either order of
  // arrival, so a resumed run at the same count repeats the straight one.
  const int before = omp_get_max_threads();
  omp_set_num_threads(2);
  expectResumeIsBitIdentical(
      "precision = \"float\"\n" + test::miniMillingScene("compressive_strength = 5e6\n"
                                                         "crushed_damping_ratio = 0.5\n"
                                                         "crushed_friction = 0.3",
                                                         "friction = 0.1"),
      "two_threads");
  omp_set_num_threads(before);
}

TEST(Checkpoint, DamagedTruncatedOrForeignIsRefused) {
  const auto model = test::modelFromToml(test::miniMillingScene(""));
  State state = makeInitialState(*model);
  for (int k = 0; k < 20; ++k) step(*model, state);
  const std::string path = tempPath("refused");
  writeCheckpoint(path, *model, state, {});
  const std::vector<char> whole = fileBytes(path);
  EXPECT_EQ(refusal(path), "");

  for (std::size_t cut :
       {std::size_t{0}, std::size_t{5}, std::size_t{40}, whole.size() / 2, whole.size() - 1}) {
    writeBytes(path, std::vector<char>(whole.begin(), whole.begin() + cut));
    const std::string m = refusal(path);
    EXPECT_NE(m.find("cannot be resumed"), std::string::npos) << "cut at " << cut << ": " << m;
  }
  std::vector<char> flipped = whole;
  flipped[flipped.size() / 2] ^= 0x10;
  writeBytes(path, flipped);
  EXPECT_NE(refusal(path).find("checksum"), std::string::npos) << refusal(path);

  // The version string follows the magic line and the format number.
  std::vector<char> foreign = whole;
  const std::string version = propiceVersion();
  const std::size_t at = std::string("PROPICE CHECKPOINT\n").size() + 4 + 8;
  ASSERT_EQ(std::string(foreign.begin() + at, foreign.begin() + at + version.size()), version);
  foreign[at] = foreign[at] == '9' ? '8' : '9';
  writeBytes(path, foreign);
  EXPECT_NE(refusal(path).find("written by propice"), std::string::npos) << refusal(path);

  std::filesystem::remove(path);
  EXPECT_NE(refusal(path).find("no checkpoint"), std::string::npos);
}
