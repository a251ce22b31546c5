// Checks a propice-gui screenshot: the expected size, not blank, and the control panel (left
// column) and the 3D view (the rest, above the status bar) look different and both have
// content. Usage: gui_screenshot_check PNG WIDTH HEIGHT [PANEL_WIDTH]. Exit 0 when it passes.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <set>

#include "render/frame_writer.hpp"

namespace {

struct RegionStats {
  double mean[3] = {0, 0, 0};
  double variance = 0;             // of the luminance
  std::size_t distinctColors = 0;  // quantised to 5 bits per channel
};

RegionStats stats(const propice::Image& img, int x0, int y0, int x1, int y1) {
  RegionStats r;
  double sumL = 0, sumL2 = 0;
  std::set<int> colors;
  const double n = static_cast<double>(x1 - x0) * (y1 - y0);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      for (int c = 0; c < 3; ++c) r.mean[c] += p[c] / n;
      const double l = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
      sumL += l;
      sumL2 += l * l;
      colors.insert((p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3));
    }
  }
  r.variance = sumL2 / n - (sumL / n) * (sumL / n);
  r.distinctColors = colors.size();
  return r;
}

int fail(const char* what) {
  std::fprintf(stderr, "FAIL: %s\n", what);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s PNG WIDTH HEIGHT [PANEL_WIDTH]\n", argv[0]);
    return 2;
  }
  try {
    const propice::Image img = propice::readPng(argv[1]);
    const int width = std::atoi(argv[2]);
    const int height = std::atoi(argv[3]);
    const int panel = argc > 4 ? std::atoi(argv[4]) : 390;
    const int statusBar = 28;
    std::printf("%s: %d x %d\n", argv[1], img.width, img.height);
    if (img.width != width || img.height != height) return fail("wrong size");
    const RegionStats all = stats(img, 0, 0, img.width, img.height);
    const RegionStats ui = stats(img, 0, 0, panel, img.height - statusBar);
    const RegionStats scene = stats(img, panel, 0, img.width, img.height - statusBar);
    std::printf("whole: luminance variance %.1f, %zu colours\n", all.variance, all.distinctColors);
    std::printf("panel: mean (%.0f %.0f %.0f), variance %.1f, %zu colours\n", ui.mean[0],
                ui.mean[1], ui.mean[2], ui.variance, ui.distinctColors);
    std::printf("scene: mean (%.0f %.0f %.0f), variance %.1f, %zu colours\n", scene.mean[0],
                scene.mean[1], scene.mean[2], scene.variance, scene.distinctColors);
    if (all.variance < 50) return fail("the image is blank");
    if (ui.variance < 20 || ui.distinctColors < 8) return fail("no controls in the panel");
    if (scene.variance < 20 || scene.distinctColors < 50) return fail("no scene in the 3D view");
    double meanDifference = 0;
    for (int c = 0; c < 3; ++c) meanDifference += std::abs(ui.mean[c] - scene.mean[c]);
    if (meanDifference < 15) return fail("panel and 3D view look the same");
    std::printf("PASS\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL: %s\n", e.what());
    return 1;
  }
}
