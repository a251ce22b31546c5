// SceneView through OSMesa without a display: a known synthetic frame (box body, particle block
// with a damaged end, a few load samples), pixel checks at projected points, golden image.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/colormap.hpp"
#include "render/frame_writer.hpp"
#include "render/offscreen_context.hpp"
#include "render/particle_culling.hpp"
#include "render/scene_view.hpp"

namespace propice {
namespace {

namespace fs = std::filesystem;

// Closed cube of edge `a` centred at the origin, each face split into n x n quads,
// counter-clockwise seen from outside.
PanelMesh cubeMesh(double a, int n) {
  PanelMesh mesh;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int base = static_cast<int>(mesh.vertices.size());
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          Vec3 p;
          p[axis] = side ? 0.5 * a : -0.5 * a;
          p[u] = a * (static_cast<double>(i) / n - 0.5);
          p[v] = a * (static_cast<double>(j) / n - 0.5);
          mesh.vertices.push_back(p);
        }
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const int p0 = base + j * (n + 1) + i, p1 = p0 + 1, p2 = p0 + n + 2, p3 = p0 + n + 1;
          if (side) {
            mesh.quads.push_back({p0, p1, p2, p3});
          } else {
            mesh.quads.push_back({p0, p3, p2, p1});
          }
          mesh.group.push_back(0);
        }
    }
  mesh.groupNames = {"body"};
  return mesh;
}

constexpr double kDx = 0.01;
// Particle block: x in [0.10, 0.30], y in [-0.05, 0.05], z in [-0.05, 0.05]; damage 0.8 for
// x < 0.15 (the end facing the body), intact elsewhere; one detached particle.
Snapshot blockSnapshot() {
  Snapshot s;
  s.step = 1234;
  s.time_s = 0.004;
  s.dt_s = 1e-6;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 20; ++i) {
        const float x = static_cast<float>(0.10 + kDx * (i + 0.5));
        const float y = static_cast<float>(-0.05 + kDx * (j + 0.5));
        const float z = static_cast<float>(-0.05 + kDx * (k + 0.5));
        s.positions.insert(s.positions.end(), {x, y, z});
        s.damage.push_back(x < 0.15f ? 0.8f : 0.0f);
        s.speed.push_back(1.0f);
        s.detached.push_back(0);
      }
  s.positions.insert(s.positions.end(), {0.07f, 0.0f, 0.09f});
  s.damage.push_back(1.0f);
  s.speed.push_back(5.0f);
  s.detached.push_back(1);
  s.bodyPoses.push_back(BodyPose{});
  for (int i = 0; i <= 40; ++i) {
    LoadSample sample;
    sample.time_s = 1e-4 * i;
    BodyLoad load;
    load.total.force = Vec3(-100.0 * std::sin(0.3 * i), 0, 0);
    load.total.moment = Vec3(-20.0 * std::sin(0.3 * i + 1), 0, 0);
    sample.bodies.push_back(load);
    s.loadHistory.push_back(sample);
  }
  s.stats.particles = s.damage.size();
  s.stats.brokenBondFraction = 0.05;
  s.stats.stepsPerSecond = 1000;
  return s;
}

ViewOptions sideOptions(int width, int height) {
  ViewOptions o;
  o.width = width;
  o.height = height;
  o.camera = "side";
  o.title = "test: block and cube";
  o.chartDuration_s = 0.005;
  return o;
}

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override { unsetenv("DISPLAY"); }
};

double saturation(const std::uint8_t* p) {
  return std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]});
}

// Mean colour in a (2r+1)^2 window around a pixel.
std::array<double, 3> meanColor(const Image& img, double cx, double cy, int r) {
  std::array<double, 3> sum{0, 0, 0};
  int count = 0;
  for (int y = static_cast<int>(cy) - r; y <= static_cast<int>(cy) + r; ++y)
    for (int x = static_cast<int>(cx) - r; x <= static_cast<int>(cx) + r; ++x) {
      if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
      for (int k = 0; k < 3; ++k) sum[static_cast<std::size_t>(k)] += img.pixel(x, y)[k];
      ++count;
    }
  for (double& c : sum) c /= std::max(1, count);
  return sum;
}

// The chart's time axis: the run's duration by default, the last chartWindow_s (the GUI's
// rolling window) when one is set.
TEST_F(RenderTest, ChartTimeAxisSpansTheRunOrTheRollingWindow) {
  OffscreenContext context(320, 240);
  const Snapshot snap = blockSnapshot();  // samples every 0.1 ms up to 4 ms, t = 4 ms
  SceneView whole({cubeMesh(0.1, 2)}, sideOptions(320, 240));
  whole.update(snap, OverlayText{});
  EXPECT_NEAR(whole.chartTimeAxis()[0], 0.0, 1e-9);
  EXPECT_NEAR(whole.chartTimeAxis()[1], 5.0, 1e-9);  // chartDuration_s = 5 ms
  ViewOptions o = sideOptions(320, 240);
  o.chartWindow_s = 1e-3;
  SceneView rolling({cubeMesh(0.1, 2)}, o);
  rolling.update(snap, OverlayText{});
  EXPECT_NEAR(rolling.chartTimeAxis()[0], 3.0, 1e-6);
  EXPECT_NEAR(rolling.chartTimeAxis()[1], 4.0, 1e-6);
}

TEST(ParticleCulling, LatticeSpacingAndSurfaceOfACube) {
  std::vector<float> positions;
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i)
        positions.insert(positions.end(), {0.002f * i + 1.0f, 0.002f * j, 0.002f * k - 3.0f});
  const double dx = estimateLatticeSpacing(positions);
  EXPECT_NEAR(dx, 0.002, 1e-6);
  std::vector<float> normals;
  const auto surface = surfaceMask(positions, dx, &normals);
  int count = 0;
  for (auto s : surface) count += s;
  EXPECT_EQ(count, 125 - 27);
  // Centre of the -x face: normal -x; the centre particle is interior.
  const std::size_t faceCentre = (2 * 5 + 2) * 5 + 0, centre = (2 * 5 + 2) * 5 + 2;
  EXPECT_FLOAT_EQ(normals[3 * faceCentre], -1.0f);
  EXPECT_EQ(surface[centre], 0);
}

TEST_F(RenderTest, FrameShowsBodyDamageColoursAndChart) {
  const int w = 640, h = 360;
  OffscreenContext context(w, h);
  SceneView view({cubeMesh(0.1, 4)}, sideOptions(w, h));
  const Snapshot s = blockSnapshot();
  view.update(s, OverlayText{15, 1, ""});
  view.render(context);
  // 2000 block particles, of which 8 x 8 x 16 are interior and intact... except the damaged end.
  EXPECT_LT(view.visibleParticleCount(), s.particleCount());
  EXPECT_NEAR(view.latticeSpacing(), kDx, 1e-6);

  FrameWriter writer;
  const fs::path png = fs::temp_directory_path() / "propice_render_test_frame.png";
  const Image img = writer.write(view.renderWindow(), png.string());
  ASSERT_TRUE(fs::exists(png));
  EXPECT_FALSE(fs::exists(png.string() + ".tmp"));
  const Image back = readPng(png.string());
  EXPECT_EQ(back.width, w);
  EXPECT_EQ(back.height, h);
  EXPECT_EQ(compareImages(img, back, 0).differingPixels, 0u);

  // Pixel variance: a real picture, not a cleared buffer.
  double mean = 0, sq = 0;
  for (std::uint8_t c : img.rgb) {
    mean += c;
    sq += double(c) * c;
  }
  mean /= img.rgb.size();
  const double variance = sq / img.rgb.size() - mean * mean;
  EXPECT_GT(variance, 200.0);

  // The side camera looks along +y: the block's near face is y = -0.05.
  const auto damagedPx = view.worldToPixel(Vec3(0.125, -0.05, 0.0));
  const auto intactPx = view.worldToPixel(Vec3(0.25, -0.05, 0.0));
  const auto bodyPx = view.worldToPixel(Vec3(0.0, -0.05, 0.0));
  for (const auto& p : {damagedPx, intactPx, bodyPx}) {
    ASSERT_GT(p[0], 0);
    ASSERT_LT(p[0], w);
    ASSERT_GT(p[1], 0);
    ASSERT_LT(p[1], view.chartViewport().y0);
  }
  const auto damaged = meanColor(img, damagedPx[0], damagedPx[1], 2);
  const auto intact = meanColor(img, intactPx[0], intactPx[1], 2);
  const auto body = meanColor(img, bodyPx[0], bodyPx[1], 2);
  // Damage 0.8 maps to viridis' green: green well above blue and red.
  const Rgb expected = viridis((0.8 - 0.05) / 0.95);
  EXPECT_GT(expected[1], expected[2]);
  EXPECT_GT(damaged[1], damaged[2] + 40) << damaged[0] << " " << damaged[1] << " " << damaged[2];
  EXPECT_GT(damaged[1], damaged[0] + 20);
  // Intact: the calm light grey, nearly unsaturated and bright.
  EXPECT_LT(
      std::max({intact[0], intact[1], intact[2]}) - std::min({intact[0], intact[1], intact[2]}), 35)
      << intact[0] << " " << intact[1] << " " << intact[2];
  EXPECT_GT(intact[0] + intact[1] + intact[2], 3 * 120);
  // Body: bronze, red above blue.
  EXPECT_GT(body[0], body[2] + 30) << body[0] << " " << body[1] << " " << body[2];

  // The chart strip has lines and text: many non-white pixels and some coloured ones.
  const PixelRect chart = view.chartViewport();
  ASSERT_GT(chart.y1, chart.y0);
  std::size_t dark = 0, coloured = 0, total = 0;
  for (int y = chart.y0; y < chart.y1; ++y)
    for (int x = chart.x0; x < chart.x1; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      ++total;
      if (p[0] + p[1] + p[2] < 3 * 200) ++dark;
      if (saturation(p) > 80) ++coloured;
    }
  EXPECT_GT(dark, total / 100);
  EXPECT_GT(coloured, 200u);
}

TEST_F(RenderTest, HideIntactSendsOnlyDamagedAndDetached) {
  OffscreenContext context(320, 180);
  ViewOptions o = sideOptions(320, 180);
  o.hideIntact = true;
  SceneView view({cubeMesh(0.1, 2)}, o);
  const Snapshot s = blockSnapshot();
  view.update(s);
  view.render(context);
  std::size_t damaged = 0;
  for (float d : s.damage) damaged += d >= 0.05f ? 1 : 0;
  EXPECT_EQ(view.visibleParticleCount(), damaged);
}

// Culling is only worth having if it hides nothing: with it off every particle is sent, and
// the picture is the same but for the few pixels where interior points show through the gaps
// between surface points at the silhouette.
TEST_F(RenderTest, CullingSendsFewerParticlesForTheSamePicture) {
  const int w = 640, h = 360;
  OffscreenContext context(w, h);
  const Snapshot s = blockSnapshot();
  std::array<Image, 2> images;
  std::array<std::size_t, 2> sent{};
  for (int cull = 0; cull < 2; ++cull) {
    ViewOptions o = sideOptions(w, h);
    o.cullHidden = cull == 1;
    SceneView view({cubeMesh(0.1, 4)}, o);
    view.update(s, OverlayText{15, 1, ""});
    view.render(context);
    images[cull] = FrameWriter().capture(view.renderWindow());
    sent[cull] = view.visibleParticleCount();
  }
  EXPECT_EQ(sent[0], s.particleCount());
  EXPECT_LT(sent[1], s.particleCount() * 3 / 4);
  const ImageDifference d = compareImages(images[0], images[1], 24);
  EXPECT_LE(d.differingFraction, 0.002) << d.differingPixels << " pixels differ";
}

TEST_F(RenderTest, EveryCameraPresetRendersAndUnknownOnesAreRejected) {
  OffscreenContext context(320, 180);
  const Snapshot s = blockSnapshot();
  for (const std::string& preset : SceneView::cameraPresets()) {
    ViewOptions o = sideOptions(320, 180);
    o.camera = preset;
    o.clipPlane = preset == "cut";
    o.showEdges = preset == "iso";
    SceneView view({cubeMesh(0.1, 2)}, o);
    view.update(s);
    view.render(context);
    FrameWriter writer;
    const Image img = writer.capture(view.renderWindow());
    ASSERT_EQ(img.width, 320);
    // The block's centre is inside the scene viewport for every preset.
    const auto c = view.worldToPixel(Vec3(0.2, 0, 0));
    EXPECT_GT(c[0], 0) << preset;
    EXPECT_LT(c[0], 320) << preset;
    EXPECT_GT(c[1], 0) << preset;
    EXPECT_LT(c[1], 180) << preset;
  }
  ViewOptions bad = sideOptions(320, 180);
  bad.camera = "top";
  EXPECT_THROW(SceneView({}, bad), std::exception);
}

TEST_F(RenderTest, GoldenImage) {
  const int w = 320, h = 180;
  OffscreenContext context(w, h);
  SceneView view({cubeMesh(0.1, 4)}, sideOptions(w, h));
  view.update(blockSnapshot(), OverlayText{15, 1, ""});
  view.render(context);
  FrameWriter writer;
  const Image img = writer.capture(view.renderWindow());
  const std::string golden = std::string(PROPICE_RENDER_GOLDEN_DIR) + "/side_320x180.png";
  const char* update = std::getenv("PROPICE_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    writePng(img, golden, 9);
    GTEST_SKIP() << "golden image written: " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << "missing " << golden
                                  << "; create it with PROPICE_UPDATE_GOLDEN=1";
  const Image reference = readPng(golden);
  // Per-pixel tolerance and an allowed fraction of differing pixels absorb font hinting and
  // rasteriser differences between Mesa versions; a wrong colour map or camera fails.
  const ImageDifference d = compareImages(img, reference, 24);
  const fs::path actual = fs::temp_directory_path() / "propice_golden_actual.png";
  if (d.differingFraction > 0.01) writePng(img, actual.string());
  EXPECT_LE(d.differingFraction, 0.01)
      << d.differingPixels << " pixels differ (max " << d.maxChannelDifference
      << "); this run's image: " << actual << "; regenerate with PROPICE_UPDATE_GOLDEN=1";
}

}  // namespace
}  // namespace propice
