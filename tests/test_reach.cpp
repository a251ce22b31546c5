// The auto-sized ice domain (core/reach.hpp, ice.extent = "auto"): it keeps fewer particles
// than the block and holds cut faces: by default (auto_held_faces = "upstream") only those
// the feed carries into the cut, with "all" every one.
#include <gtest/gtest.h>

#include "core/model.hpp"
#include "test_support.hpp"

using namespace propice;

namespace {

// The mini-milling scene on a larger block (grown away from the propeller: +x, +/-y, +z).
std::shared_ptr<const Model> millingModel(const std::vector<std::string>& extra) {
  std::vector<std::string> overrides = {"ice.size=[0.1, 0.3, 0.1]",
                                        "ice.center=[0.056, 0.0, 0.18]"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return test::modelFromToml(test::miniMillingScene(""), overrides);
}

std::size_t count(const std::vector<std::uint8_t>& flags) {
  std::size_t n = 0;
  for (auto f : flags) n += f;
  return n;
}

}  // namespace

TEST(Reach, AutoExtentKeepsLessAndHoldsItsCutFaces) {
  const auto block = millingModel({});
  const auto all = millingModel({"ice.extent=auto", "ice.auto_held_faces=all"});
  EXPECT_EQ(all->fullBlockParticles, block->particleCount());
  EXPECT_LT(all->particleCount(), block->particleCount() / 2);
  EXPECT_GT(all->particleCount(), 0u);
  // The block's own held face (+x) lies outside this short run's reach: what is held now
  // is the cut faces.
  EXPECT_GT(count(all->held), 0u);
  EXPECT_LT(count(all->held), all->particleCount());
}

TEST(Reach, UpstreamHoldsOnlyTheFacesTheFeedBringsIn) {
  const auto all = millingModel({"ice.extent=auto", "ice.auto_held_faces=all"});
  const auto upstream = millingModel({"ice.extent=auto"});     // the default
  ASSERT_EQ(upstream->particleCount(), all->particleCount());  // the same domain
  const std::size_t heldAll = count(all->held), heldUp = count(upstream->held);
  EXPECT_GT(heldUp, 0u);
  EXPECT_LT(heldUp, heldAll);
  // A subset of the cut faces, on the side the ice comes from (the feed is -x, so +x).
  double xHeld = 0, xAll = 0;
  for (std::size_t i = 0; i < upstream->particleCount(); ++i) {
    if (upstream->held[i]) {
      EXPECT_TRUE(all->held[i]) << "particle " << i;
      xHeld += upstream->reference[i].x();
    }
    xAll += upstream->reference[i].x();
  }
  EXPECT_GT(xHeld / static_cast<double>(heldUp),
            xAll / static_cast<double>(upstream->particleCount()));
}
